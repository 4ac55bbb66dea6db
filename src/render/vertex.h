// The renderer's vertex and per-instance formats, and the triangle lists it
// builds on the CPU and uploads once (private to src/render/, no GL).
// Threading: plain data.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace lavender::render {

struct Vertex {
  float position[3];
  float normal[3];
  float colour[3];  // linear RGB (decode_srgb of the files' colours)
  float uv[2];      // base-colour texture coordinates (0 where the mesh has none)
};

// Per-instance attributes: (x, y, z, scale), (cos yaw, sin yaw, -, -), (tint, -).
struct InstanceData {
  float position_scale[4];
  float cos_sin[4];
  float tint[4];
};

// Vertices and the indices of their triangles (three per triangle).
struct Geometry {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
};

// Meshes and soil come with display (sRGB) colours, as people pick them; the
// shaders light in linear space.
inline float decode_srgb(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
inline float encode_srgb(float c) { return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }

}  // namespace lavender::render
