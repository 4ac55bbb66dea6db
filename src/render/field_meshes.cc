// load_model_meshes (renderer.h): a field's models' meshes, from the paths
// the generator resolved. Apart from renderer.cc: it needs no GL.
#include "lavender/render/renderer.h"

namespace lavender::render {

mesh::ModelMeshes load_model_meshes(const field::Field& field) {
  mesh::ModelMeshes meshes;
  meshes.reserve(field.models.size());
  for (const field::Model& model : field.models) meshes.push_back(mesh::load_model_levels(model.lods));
  return meshes;
}

}  // namespace lavender::render
