#!/usr/bin/env python3
"""Writes the Husky's simple visual meshes (ASCII PLY with vertex colours).

They are the project's own, coarse stand-ins for the real robot's meshes: a
chassis (body box with a yellow top plate and black bumpers), a wheel (a
24-sided cylinder with a grey hub) and a D435-sized camera. Sizes are the ones
husky.urdf uses; rerun this after changing them:

    python3 assets/husky/make_meshes.py
"""
import math
import os

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "meshes")


def box(lo, hi, rgb):
    """8 vertices, 12 outward-facing triangles of an axis-aligned box."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    f = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
         (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]
    return [(p, rgb) for p in v], f


def cylinder_y(radius, width, y_offset, sides, rgb):
    """A cylinder along y, centred at y_offset, with capped ends."""
    verts, faces = [], []
    for end in (-1, 1):
        y = y_offset + end * width / 2
        verts.append(((0.0, y, 0.0), rgb))
        for k in range(sides):
            a = 2 * math.pi * k / sides
            verts.append(((radius * math.cos(a), y, radius * math.sin(a)), rgb))
    n = sides + 1
    for k in range(sides):
        a, b = 1 + k, 1 + (k + 1) % sides
        faces.append((0, a, b))                  # -y cap, normal towards -y
        faces.append((n, n + b, n + a))          # +y cap
        faces.append((a, n + a, n + b))          # side
        faces.append((a, n + b, b))
    return verts, faces


def merge(*parts):
    verts, faces = [], []
    for v, f in parts:
        base = len(verts)
        verts += v
        faces += [tuple(base + i for i in tri) for tri in f]
    return verts, faces


def write_ply(name, mesh):
    verts, faces = mesh
    with open(os.path.join(HERE, name), "w", newline="\n") as out:
        out.write("ply\nformat ascii 1.0\ncomment lavender: made by make_meshes.py\n")
        out.write(f"element vertex {len(verts)}\n")
        out.write("property float x\nproperty float y\nproperty float z\n")
        out.write("property uchar red\nproperty uchar green\nproperty uchar blue\n")
        out.write(f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
        for (x, y, z), (r, g, b) in verts:
            out.write(f"{x:.4f} {y:.4f} {z:.4f} {r} {g} {b}\n")
        for tri in faces:
            out.write("3 " + " ".join(str(i) for i in tri) + "\n")


BLACK, YELLOW, GREY, DARK = (25, 25, 25), (230, 190, 20), (150, 150, 150), (40, 40, 40)

# Chassis in base_link's frame (base_link is at axle height, 0.165 m above
# the ground): body 0.13..0.39 m above the ground, bumpers front and rear.
write_ply("chassis.ply", merge(
    box((-0.42, -0.23, -0.035), (0.42, 0.23, 0.195), BLACK),
    box((-0.45, -0.285, 0.195), (0.45, 0.285, 0.225), YELLOW),
    box((0.42, -0.30, 0.0), (0.495, 0.30, 0.06), BLACK),
    box((-0.495, -0.30, 0.0), (-0.42, 0.30, 0.06), BLACK)))
write_ply("wheel.ply", merge(
    cylinder_y(0.165, 0.11, 0.0, 24, DARK),
    cylinder_y(0.08, 0.116, 0.0, 12, GREY)))
write_ply("camera.ply", box((-0.0125, -0.045, -0.0125), (0.0125, 0.045, 0.0125), GREY))
