#include "lavender/mesh/mesh.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>

#include <assimp/GltfMaterial.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "model_files.h"
#include "obj_indices.h"
#include "ply_layout.h"
#include "texture.h"

namespace lavender::mesh {
namespace fs = std::filesystem;

Eigen::AlignedBox3f Mesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& p : positions) box.extend(p);
  return box;
}

bool Mesh::textured() const {
  return std::any_of(parts.begin(), parts.end(), [&](const Part& part) {
    return part.material >= 0 && materials[static_cast<std::size_t>(part.material)].base_colour != nullptr;
  });
}

namespace {

std::string lower_extension(const fs::path& file) {
  std::string extension = file.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

// The scene's materials as the mesh's, made on first use, with one Texture
// per image shared by the materials that use it.
class MaterialTable {
 public:
  MaterialTable(const aiScene& scene, const fs::path& file, std::vector<MtlMaterial> obj_materials,
                const LoadOptions& options)
      : scene_(scene), file_(file), obj_materials_(std::move(obj_materials)), options_(options) {}

  // The mesh's index of the scene's material `k`, added to `out` on first use.
  int index(unsigned k, std::vector<Material>& out) {
    if (k >= scene_.mNumMaterials) return -1;
    const auto [at, added] = indices_.try_emplace(k, static_cast<int>(out.size()));
    if (added) out.push_back(convert(*scene_.mMaterials[k]));
    return at->second;
  }

  // Vertex i's colour, sRGB-encoded (Mesh::colours): the file's vertex
  // colours, else `given` (material_colour), else white under a texture,
  // else the default. glTF's are linear and multiply (baseColorFactor x
  // COLOR_0); the other formats' are taken as written, display colours.
  Eigen::Vector3f vertex_colour(const std::optional<Eigen::Vector3f>& given, const aiMesh& m, unsigned i,
                                bool textured) const {
    const std::optional<Eigen::Vector3f> vertex =
        m.HasVertexColors(0) ? std::optional(Eigen::Vector3f(m.mColors[0][i].r, m.mColors[0][i].g, m.mColors[0][i].b))
                             : std::nullopt;
    if (!given && !vertex) return textured ? Eigen::Vector3f::Ones() : options_.default_colour;
    if (!gltf()) return vertex ? *vertex : *given;
    const Eigen::Vector3f one = Eigen::Vector3f::Ones();
    return vertex.value_or(one).cwiseProduct(given.value_or(one)).unaryExpr([](float c) { return encode_srgb(c); });
  }

  // The material's diffuse (base) colour, as the file gives it.
  std::optional<Eigen::Vector3f> material_colour(unsigned k) const {
    if (k >= scene_.mNumMaterials) return std::nullopt;
    const aiMaterial& material = *scene_.mMaterials[k];
    if (lower_extension(file_) == ".obj" && !obj_gives_colour(material)) return std::nullopt;  // assimp fills in 0.6 grey
    aiColor4D c;
    if (material.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS || material.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
      return Eigen::Vector3f(c.r, c.g, c.b);
    }
    return std::nullopt;
  }

 private:
  bool gltf() const {
    const std::string extension = lower_extension(file_);
    return extension == ".gltf" || extension == ".glb";
  }

  // sRGB's encoding of a linear value in [0, 1].
  // In double, so that 1 stays exactly 1.
  static float encode_srgb(float linear) {
    const double c = std::clamp(double(linear), 0.0, 1.0);
    return float(c <= 0.0031308 ? 12.92 * c : std::min(1.0, 1.055 * std::pow(c, 1.0 / 2.4) - 0.055));
  }

  bool obj_gives_colour(const aiMaterial& material) const {
    const std::string name = material.GetName().C_Str();
    return std::any_of(obj_materials_.begin(), obj_materials_.end(),
                       [&](const MtlMaterial& m) { return m.name == name && m.has_diffuse_colour; });
  }

  // The path of the material's first texture of `type`, blanks at its end dropped.
  static std::optional<std::string> texture_path(const aiMaterial& material, aiTextureType type) {
    aiString path;
    if (material.GetTexture(type, 0, &path) != AI_SUCCESS) return std::nullopt;
    std::string text = path.C_Str();
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    if (text.empty()) return std::nullopt;
    return text;
  }

  // An image's bytes and its name: embedded in the scene ("*k") or a file
  // beside the model.
  std::pair<std::string, std::string> image(const std::string& path) const {
    if (const aiTexture* embedded = scene_.GetEmbeddedTexture(path.c_str())) {
      const std::string source = file_.string() + "#image " + path.substr(path.starts_with('*') ? 1 : 0);
      if (embedded->mHeight != 0) {
        throw InputError(source + ": an embedded image must be PNG or JPEG bytes, not assimp texels");
      }
      return {std::string(reinterpret_cast<const char*>(embedded->pcData), embedded->mWidth), source};
    }
    const fs::path image_file = file_.parent_path() / path;
    return {io::read_file(image_file, "image"), image_file.string()};
  }

  std::shared_ptr<const Texture> texture(const std::string& colour_path, const std::optional<std::string>& alpha_path) {
    const std::string key = colour_path + (alpha_path ? "\n" + *alpha_path : "");
    auto& shared = textures_[key];
    if (!shared) {
      const auto [bytes, source] = image(colour_path);
      Texture texture = decode_texture(bytes, source);
      if (alpha_path) {
        const auto [alpha_bytes, alpha_source] = image(*alpha_path);
        texture = with_alpha_from(std::move(texture), alpha_bytes, alpha_source);
      }
      shared = std::make_shared<const Texture>(std::move(texture));
    }
    return shared;
  }

  Material convert(const aiMaterial& material) {
    Material out;
    out.name = material.GetName().C_Str();
    // glTF's base colour is also assimp's diffuse texture; OBJ's map_Kd is diffuse only.
    auto colour_path = texture_path(material, aiTextureType_BASE_COLOR);
    if (!colour_path) colour_path = texture_path(material, aiTextureType_DIFFUSE);
    const auto alpha_path = texture_path(material, aiTextureType_OPACITY);  // OBJ's map_d
    if (!colour_path) {
      if (alpha_path) {
        throw InputError(file_.string() + ": material '" + out.name + "': an opacity map (map_d '" + *alpha_path +
                         "') without a base-colour texture (map_Kd) is not drawn; give both or neither");
      }
      return out;
    }
    out.base_colour = texture(*colour_path, alpha_path);
    aiString mode;
    if (material.Get(AI_MATKEY_GLTF_ALPHAMODE, mode) == AI_SUCCESS) {
      // glTF: MASK with its cutoff; BLEND drawn as MASK at 0.5 (the renderer
      // has no sorted transparency); OPAQUE ignores the texture's alpha.
      const std::string m = mode.C_Str();
      out.alpha_test = m == "MASK" || m == "BLEND";
      float cutoff = 0.5f;
      if (m == "MASK" && material.Get(AI_MATKEY_GLTF_ALPHACUTOFF, cutoff) == AI_SUCCESS) out.alpha_cutoff = cutoff;
    } else {
      out.alpha_test = out.base_colour->has_transparency;  // formats without an alpha mode: cut-outs where the image has them
    }
    return out;
  }

  const aiScene& scene_;
  const fs::path& file_;
  const std::vector<MtlMaterial> obj_materials_;
  const LoadOptions& options_;
  std::map<unsigned, int> indices_;
  std::map<std::string, std::shared_ptr<const Texture>> textures_;
};

// Sets the primitive types a mesh's faces really have (an importer, or a
// step, may claim others). False when a face has no index left: assimp's
// FindDegenerates leaves such faces of malformed vertex data (NaNs), and
// the later steps read past them.
bool set_primitive_types(aiMesh& m) {
  unsigned types = 0;
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const unsigned n = m.mFaces[f].mNumIndices;
    if (n == 0) return false;
    types |= n == 1 ? aiPrimitiveType_POINT : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE
                                                                                     : aiPrimitiveType_POLYGON;
  }
  m.mPrimitiveTypes = types;
  return true;
}

// The file's axes turned into the project's (z up): kY maps (x, y, z) to (x, -z, y).
Eigen::Vector3f to_z_up(const aiVector3D& v, UpAxis up) {
  return up == UpAxis::kY ? Eigen::Vector3f(v.x, -v.z, v.y) : Eigen::Vector3f(v.x, v.y, v.z);
}

// Appends one assimp mesh's vertices and triangles as a part.
void append_mesh(const aiMesh& m, const aiMatrix4x4& transform, const aiMatrix3x3& normal_transform,
                 MaterialTable& materials, const LoadOptions& options, Mesh& out) {
  const auto base = static_cast<std::uint32_t>(out.positions.size());
  const int material = materials.index(m.mMaterialIndex, out.materials);
  const bool textured = material >= 0 && out.materials[static_cast<std::size_t>(material)].base_colour != nullptr;
  if (textured && !m.HasTextureCoords(0)) {
    throw InputError(out.source + ": mesh '" + m.mName.C_Str() + "' has a texture but no texture coordinates");
  }
  const std::optional<Eigen::Vector3f> given = materials.material_colour(m.mMaterialIndex);
  for (unsigned i = 0; i < m.mNumVertices; ++i) {
    const aiVector3D p = transform * m.mVertices[i];
    out.positions.push_back(to_z_up(p * options.scale, options.up) + options.offset);
    aiVector3D n = m.HasNormals() ? normal_transform * m.mNormals[i] : aiVector3D(0, 0, 1);
    if (n.SquareLength() > 0) n.Normalize();
    out.normals.push_back(to_z_up(n, options.up));
    out.colours.push_back(materials.vertex_colour(given, m, i, textured));
    // assimp's v runs bottom to top (OpenGL's); Mesh::uvs' from the image's first row.
    const aiVector3D uv = textured ? m.mTextureCoords[0][i] : aiVector3D(0, 1, 0);
    out.uvs.emplace_back(uv.x, 1.0f - uv.y);
  }
  const auto first = static_cast<std::uint32_t>(out.indices.size());
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3) continue;  // degenerate leftovers of triangulation
    for (unsigned j = 0; j < 3; ++j) out.indices.push_back(base + face.mIndices[j]);
  }
  const auto count = static_cast<std::uint32_t>(out.indices.size()) - first;
  if (!out.parts.empty() && out.parts.back().material == material) {
    out.parts.back().index_count += count;  // the same material again: one part
  } else if (count > 0) {
    out.parts.push_back({first, count, material});
  }
}

// Appends the triangles of `node` and its children, with the transforms from
// the root applied (normals by the inverse transpose).
void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, MaterialTable& materials,
                 const LoadOptions& options, Mesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  aiMatrix3x3 normal_transform(transform);
  normal_transform.Inverse().Transpose();
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
    if ((m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;  // points and lines
    append_mesh(m, transform, normal_transform, materials, options, out);
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    append_node(scene, *node.mChildren[c], transform, materials, options, out);
  }
}

// Checks what assimp would read out of bounds or skip in silence, by the
// file's kind; returns an OBJ's materials (which give a colour), and
// appends the files it names to `named` when given.
std::vector<MtlMaterial> check_before_assimp(const fs::path& file, std::vector<fs::path>* named = nullptr) {
  const std::string extension = lower_extension(file);
  const std::string name = file.string();
  if (extension == ".ply") check_ply_layout(io::read_file(file), name);
  if (extension == ".obj") {
    const std::string bytes = io::read_file(file);
    check_obj_indices(bytes, name);
    return check_obj_files(file, bytes, named);
  }
  if (extension == ".gltf" || extension == ".glb") {
    check_gltf_files(file, io::read_file(file), extension == ".glb", named);
  }
  return {};
}

}  // namespace

std::vector<fs::path> files_read_by(const fs::path& file) {
  io::check_input_file(file, "mesh file");
  std::vector<fs::path> files{file};
  check_before_assimp(file, &files);
  return files;
}

Mesh load_mesh(const std::filesystem::path& file, const LoadOptions& options) {
  const std::string name = file.string();
  io::check_input_file(file, "mesh file");
  if (!(options.scale > 0)) throw InputError(name + ": mesh scale must be > 0");
  std::vector<MtlMaterial> obj_materials = check_before_assimp(file);
  Assimp::Importer importer;
  // Smooth normals with joined vertices: flat normals would split every
  // vertex (3x the vertices). Lines and points are dropped.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Assimp turns a Z_UP Collada file into its own y-up convention; the
  // project is z-up (REP-103), so keep the file's axes as they are.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // The post-processing in three calls, in assimp's own order of its steps
  // (as if requested at once): ValidateDataStructure first, as the
  // importers pass on out-of-range face indices of a malformed file, which
  // the other steps would follow out of bounds; FindDegenerates, which may
  // shrink a polygon to a triangle but leaves the mesh marked as holding
  // polygons, on which Triangulate aborts the process (both found by
  // tests/fuzz/); then, with the primitive types recomputed from the faces,
  // the rest.
  const auto read = [&](const aiScene* scene) {
    if (scene == nullptr || scene->mRootNode == nullptr) {
      throw InputError(name + ": cannot be read as a mesh (" + importer.GetErrorString() + ")");
    }
    return scene;
  };
  read(importer.ReadFile(name, aiProcess_ValidateDataStructure));
  const aiScene* scene = read(importer.ApplyPostProcessing(aiProcess_FindDegenerates));
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    if (!set_primitive_types(*scene->mMeshes[k])) {
      throw InputError(name + ": mesh " + std::to_string(k) + ": a face has no distinct vertex (malformed vertex data)");
    }
  }
  scene = read(importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                            aiProcess_GenSmoothNormals | aiProcess_SortByPType));
  Mesh out;
  out.source = name;
  MaterialTable materials(*scene, file, std::move(obj_materials), options);
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), materials, options, out);
  if (out.indices.empty()) throw InputError(name + ": holds no triangles");
  if (!out.textured()) {  // colours only (Mesh's contract)
    out.uvs.clear();
    out.materials.clear();
    out.parts.clear();
  }
  return out;
}

}  // namespace lavender::mesh
