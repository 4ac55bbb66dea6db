// Scene (scene.h): the tables built on the CPU (scene_tables.h), uploaded
// once. Threading: as scene.h says.
#include "lavender/render/scene.h"

#include "gl_objects.h"

namespace lavender::render {

namespace {

// A base-colour texture: sRGB, so that filtering and mipmaps average linear
// light; rows as given (the first is v = 0, as the meshes' uvs take it).
// Bilinear within the nearest mipmap, not between two: on llvmpipe the
// textured frame of the render benchmark costs 1.23 x the untextured one
// so, 1.35 x with trilinear filtering, and at 224 x 224 the seams between
// mipmap levels do not show.
GLuint upload_texture(const mesh::Texture& t) {
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, t.width, t.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glBindTexture(GL_TEXTURE_2D, 0);
  return id;
}

}  // namespace

SceneGpu::SceneGpu(SceneTables uploaded) : tables(std::move(uploaded)) {
  for (const auto& t : tables.textures) textures.push_back(upload_texture(*t));
  tables.textures.clear();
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
  glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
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
