// Scene (scene.h): the tables built on the CPU (scene_tables.h), uploaded
// once. Threading: as scene.h says.
#include "lavender/render/scene.h"

#include "gl_objects.h"

namespace lavender::render {

SceneGpu::SceneGpu(SceneTables uploaded) : tables(std::move(uploaded)) {
  for (MeshTable& m : tables.meshes) {
    meshes.push_back(upload_indexed(m.geometry, /*instanced=*/true));
    m.geometry = {};
  }
  if (!tables.baked.geometry.vertices.empty()) baked = upload_indexed(tables.baked.geometry, /*instanced=*/false);
  tables.baked.geometry = {};
  terrain = upload_indexed(tables.terrain.geometry, /*instanced=*/false);
  tables.terrain.geometry = {};
}

SceneGpu::~SceneGpu() {
  for (IndexedBuffers& m : meshes) m.release();
  baked.release();
  terrain.release();
}

Scene::Scene(Context& context, const field::Field& field, const mesh::ModelMeshes& meshes, const RenderParams& params)
    : context_(context), params_(params) {
  // Parameters built in code meet the rules a file's would: the same reader checks them.
  config::read_document<RenderParams>(config::from_string(config::to_json(params).dump(), "render parameters"));
  SceneTables tables = build_scene_tables(field, meshes);
  context_.make_current();
  gpu_ = std::make_unique<SceneGpu>(std::move(tables));
  check_gl("scene upload");
}

Scene::~Scene() {
  // GL objects belong to the context: make it current before deleting them.
  context_.make_current();
  gpu_.reset();
}

}  // namespace lavender::render
