// The renderer: a Field drawn from a camera pose into RGB-D frames with
// exact labels, headless through EGL (llvmpipe without a GPU). Three
// lifetimes, three types:
//
//   Context (context.h)  one per process or rendering thread: the EGL
//                        context and the compiled programs
//   Scene   (scene.h)    one per world: its GPU copies, baked levels of detail
//   View    (view.h)     one per run: framebuffer, shadow-map cache, scratch
//
//   render::Context context;
//   const render::Scene scene(context, field, field::load_model_meshes(field.models), params);
//   render::View view(scene);
//   const render::RgbdFrame frame = view.render_from_base(base, camera, lighting.at(t), seed);
//
// Rendering is deterministic: the same inputs give the same bytes, whatever
// the Context or Scene drew before. The CPU parts (levels of detail,
// culling, terrain chunks, lighting terms, projection) are in src/render/
// and need no GL.
//
// Threading: one thread at a time per Context, with everything made on it.
#pragma once

#include "lavender/render/context.h"
#include "lavender/render/scene.h"
#include "lavender/render/view.h"
