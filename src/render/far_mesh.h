// The renderer's own far and distant levels of detail (lathes around a
// model's coarse mesh, coloured by its vertex colours and textures), and the
// test that lets a mesh skip its back faces.
// Private to src/render/; CPU only, no GL.
// Threading: pure functions.
#pragma once

#include "lavender/mesh/mesh.h"

namespace lavender::render {

// How far a lathe ring reaches: a lavender bush is compact and each ring
// reaches its farthest vertex; a weed's blades or leaves cover only part of
// their hull, and its rings reach the vertices' mean distance instead.
enum class Reach { kFarthest, kMean };

// A lathe of 3 x `segments` triangles around `coarse`: a ring at its base,
// one at 55 % of its height (where the dome is widest) and an apex, each ring
// as wide and coloured as the vertices nearest that height. A polygon's mean
// width is its perimeter over pi (Cauchy), so the rings are widened by
// pi / (n sin(pi / n)): on average the silhouette is the round bush's.
// Outward-wound, so back faces can be culled.
mesh::Mesh far_mesh(const mesh::Mesh& coarse, Reach reach, int segments);

// The mean linear colour of the texels a part draws: those with alpha at
// least `cutoff` (all of them at 0), averaged in linear light; white when
// none is drawn.
Eigen::Vector3f mean_texture_colour(const mesh::Texture& texture, float cutoff);

// `m` with the vertex colours of each textured part multiplied by its
// texture's mean colour (sRGB-encoded, as Mesh::colours), for the lathe of
// a textured mesh: a far plant keeps its hue. `m`'s parts must be valid
// (scene_tables.cc checks them); a mesh without textures comes back as it is.
mesh::Mesh texture_colours(const mesh::Mesh& m);

// Whether back faces can be skipped without changing the picture: every
// triangle wound the same way round its neighbours (no directed edge used
// twice) and outwards (positive signed volume). Open edges are allowed: the
// lavender's dome is open at the ground and its stems at their ends, where
// the camera does not look in.
bool outward_oriented(const mesh::Mesh& m);

}  // namespace lavender::render
