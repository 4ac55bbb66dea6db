// load_model_meshes (scene.h): a field's models' meshes, from the paths the
// generator resolved. No GL. Threading: reentrant.
#include "lavender/render/scene.h"

namespace lavender::render {

mesh::ModelMeshes load_model_meshes(const field::Field& field) {
  mesh::ModelMeshes meshes;
  meshes.reserve(field.models.size());
  for (const field::Model& model : field.models) meshes.push_back(mesh::load_model_levels(model.lods, model.load));
  return meshes;
}

}  // namespace lavender::render
