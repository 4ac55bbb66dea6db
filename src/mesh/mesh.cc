#include "lavender/mesh/mesh.h"

#include <cctype>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "obj_indices.h"
#include "ply_layout.h"

namespace lavender::mesh {

Eigen::AlignedBox3f Mesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& p : positions) box.extend(p);
  return box;
}

namespace {

Eigen::Vector3f material_colour(const aiScene& scene, const aiMesh& m, const Eigen::Vector3f& fallback) {
  if (m.mMaterialIndex >= scene.mNumMaterials) return fallback;
  aiColor4D diffuse;
  if (scene.mMaterials[m.mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) != AI_SUCCESS) return fallback;
  return {diffuse.r, diffuse.g, diffuse.b};
}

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

// Appends the triangles of `node` and its children, with the transforms from
// the root applied (normals by the inverse transpose).
void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 const LoadOptions& options, Mesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  aiMatrix3x3 normal_transform(transform);
  normal_transform.Inverse().Transpose();
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
    if ((m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;  // points and lines
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    const Eigen::Vector3f flat = material_colour(scene, m, options.default_colour);
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
      const aiVector3D p = transform * m.mVertices[i];
      out.positions.emplace_back(p.x * options.scale, p.y * options.scale, p.z * options.scale);
      aiVector3D n = m.HasNormals() ? normal_transform * m.mNormals[i] : aiVector3D(0, 0, 1);
      if (n.SquareLength() > 0) n.Normalize();
      out.normals.emplace_back(n.x, n.y, n.z);
      if (m.HasVertexColors(0)) {
        const aiColor4D& c = m.mColors[0][i];
        out.colours.emplace_back(c.r, c.g, c.b);
      } else {
        out.colours.push_back(flat);
      }
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // degenerate leftovers of triangulation
      for (unsigned j = 0; j < 3; ++j) out.indices.push_back(base + face.mIndices[j]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) append_node(scene, *node.mChildren[c], transform, options, out);
}

}  // namespace

Mesh load_mesh(const std::filesystem::path& file, const LoadOptions& options) {
  const std::string name = file.string();
  io::check_input_file(file, "mesh file");
  if (!(options.scale > 0)) throw InputError(name + ": mesh scale must be > 0");
  std::string extension = file.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".ply") check_ply_layout(io::read_file(file), name);
  if (extension == ".obj") check_obj_indices(io::read_file(file), name);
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
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), options, out);
  if (out.indices.empty()) throw InputError(name + ": holds no triangles");
  return out;
}

}  // namespace lavender::mesh
