// The renderer's per-process part: one headless EGL context (egl_context.h)
// and the compiled shader programs. Scenes (scene.h) upload into it and Views
// (view.h) draw with it; it outlives them all. A long-lived worker keeps one
// Context, caches Scenes and makes a View per run.
//
// Threading: a Context, its Scenes and their Views are used from one thread
// at a time (each call makes the context current on the calling thread).
// For parallel rendering give each thread or process its own Context; GL
// objects are not shared between Contexts.
#pragma once

#include <memory>

#include "lavender/render/egl_context.h"

namespace lavender::render {

struct Programs;  // the compiled programs (src/render/gl_objects.h)

class Context {
 public:
  // Creates the EGL context, makes it current on the calling thread and
  // compiles the programs. Throws std::runtime_error on EGL or GL failures.
  explicit Context(DeviceChoice device = device_choice_from_env());
  // Every Scene and View made with this Context must be gone by then.
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Makes the context current on the calling thread (a no-op when it is).
  void make_current() { egl_.make_current(); }
  const ContextInfo& info() const { return egl_.info(); }

 private:
  friend class View;
  EglContext egl_;  // first in, last out: the programs are deleted while it exists
  std::unique_ptr<Programs> programs_;
};

}  // namespace lavender::render
