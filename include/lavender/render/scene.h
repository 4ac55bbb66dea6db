// A world as the renderer holds it, built once per (field, meshes, render
// parameters) and immutable afterwards: the terrain in chunks with levels of
// detail, every model's meshes at five levels (its three, and far and
// distant lathes made here), their base-colour textures (one GL texture per
// distinct mesh::Texture: sRGB, mipmapped), the plants' coarse, far and
// distant levels baked into world space, and every instance's placement,
// uploaded to the GPU once. Only the GL copies and what culling needs are kept; the Field
// and the meshes stay the caller's. Any number of Views (view.h) draw it, one
// after another; a worker may cache Scenes across runs.
//
// Threading: as its Context (context.h): one thread at a time. The Context
// must outlive the Scene, and the Scene every View made on it.
#pragma once

#include <memory>

#include "lavender/field/field.h"
#include "lavender/mesh/model_meshes.h"
#include "lavender/render/context.h"
#include "lavender/render/params.h"

namespace lavender::render {

struct SceneGpu;  // the tables and GL objects (src/render/gl_objects.h)

class Scene {
 public:
  // Builds the scene's tables on the CPU and uploads them into `context`.
  // Throws InputError when `meshes` does not match field.models, a mesh (its
  // parts, materials, uvs or textures included) or the terrain grid is
  // malformed, or `params` breaks its rules (params.h); std::runtime_error
  // on GL failures.
  Scene(Context& context, const field::Field& field, const mesh::ModelMeshes& meshes,
        const RenderParams& params = {});
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  Context& context() const { return context_; }
  const RenderParams& params() const { return params_; }

 private:
  friend class View;
  Context& context_;
  RenderParams params_;
  std::unique_ptr<SceneGpu> gpu_;
};

}  // namespace lavender::render
