// Triangle meshes loaded from files with assimp (PLY, OBJ, glTF, Collada,
// STL...). Loaded meshes are immutable and shared by the renderer and the
// physics; this module is the only place the project touches assimp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lavender::mesh {

// A base-colour image, decoded once (PNG or JPEG, from a file or embedded
// in a .glb) and shared by every mesh that uses it.
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // sRGB-encoded RGBA, 8 bits, rows top-down as in the image
  // The image file, or "<model file>#image <k>" when embedded (k: assimp's
  // index of the embedded image, "*k"); an OBJ map_d's file is added as
  // " (alpha: <file>)".
  std::string source;
  bool has_transparency = false;   // some texel's alpha is below 255
};

// What a part of a mesh is drawn with. Its colour is the vertex colours
// (Mesh::colours); a texture multiplies them.
struct Material {
  std::string name;
  std::shared_ptr<const Texture> base_colour;  // null: colours only
  bool alpha_test = false;   // texels whose alpha is below alpha_cutoff are not drawn (leaf cut-outs)
  float alpha_cutoff = 0.5f;
};

// A run of triangles drawn with one material: indices[first_index,
// first_index + index_count).
struct Part {
  std::uint32_t first_index = 0;
  std::uint32_t index_count = 0;
  int material = -1;  // index into Mesh::materials; -1: colours only
};

struct Mesh {
  std::vector<Eigen::Vector3f> positions;  // m, in the model's frame (after LoadOptions' scale, up and offset)
  std::vector<Eigen::Vector3f> normals;    // unit, one per position
  // sRGB-encoded in [0, 1], one per position: the file's vertex colours, else
  // the material's diffuse (base) colour, else LoadOptions::default_colour
  // (white under a texture).
  std::vector<Eigen::Vector3f> colours;
  // One per position when some part has a texture, else empty. u runs
  // left to right, v top to bottom of the image (v = 0: its first row, as
  // Texture::rgba holds it), whatever convention the file's format follows.
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::uint32_t> indices;      // three per triangle
  std::vector<Material> materials;         // empty: colours only
  std::vector<Part> parts;                 // cover `indices` in order; empty: one part, colours only
  std::string source;                      // the file it came from

  std::size_t triangle_count() const { return indices.size() / 3; }
  bool textured() const;                   // some part's material has a base-colour texture
  Eigen::AlignedBox3f bounds() const;
};

enum class UpAxis { kZ, kY };

struct LoadOptions {
  float scale = 1.0f;  // applied to positions (e.g. 0.001 for a mesh in mm)
  // The file's up axis. kY (glTF's convention) turns the file +90 degrees
  // about x, so that its +y becomes the project's +z (REP-103).
  UpAxis up = UpAxis::kZ;
  // Added to positions after scale and up, in metres (e.g. a catalogue
  // model's base moved to the origin).
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();
  // Used where the file has neither vertex colours nor a diffuse material colour.
  Eigen::Vector3f default_colour{0.6f, 0.6f, 0.6f};
};

// Loads every mesh of a file into one, in the file's root frame (node
// transforms applied), each assimp mesh a part with its material.
// Materials: the base-colour texture is glTF's baseColorTexture or the
// diffuse one (OBJ's map_Kd), a file beside the model (relative to the
// model file's folder, an MTL's names too) or embedded (.glb); an OBJ's
// map_d is its alpha (the mask's alpha channel, else its grey value), and
// map_d without map_Kd is refused. alpha_test: glTF's alphaMode MASK (its
// alphaCutoff) or BLEND (drawn as MASK at 0.5); other formats, where the
// texture has transparency (cutoff 0.5). A textured mesh without texture
// coordinates is refused.
// Before assimp reads the file, what it names is checked: an OBJ's mtllib
// files and every image its MTL names (map_*, bump, norm, disp, refl), a
// glTF's buffers and images; each must exist, and an image be PNG or JPEG
// by its first bytes. Throws InputError naming the file (and the file it
// names) when it is missing, a folder, empty or unreadable
// (io::check_input_file), names a missing or wrong file, cannot be parsed,
// or holds no triangles.
Mesh load_mesh(const std::filesystem::path& file, const LoadOptions& options = {});

// The files load_mesh(file) reads: `file`, then what it names (an OBJ's MTL
// files and their images, a glTF's external buffers and images), each
// checked as load_mesh checks them. For provenance. Throws as load_mesh.
std::vector<std::filesystem::path> files_read_by(const std::filesystem::path& file);

}  // namespace lavender::mesh
