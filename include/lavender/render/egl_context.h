// A headless OpenGL context through EGL: no X, Wayland or window; drawing goes
// into framebuffer objects.
//
// Device choice: a hardware EGL device (NVIDIA's, which advertises
// EGL_NV_device_cuda, or any device that is not Mesa's software one) is
// preferred, then Mesa's software device (llvmpipe), then the surfaceless
// platform. The environment variable LAVENDER_EGL_DEVICE forces the choice:
// `auto` (the default), `hardware`, `software` or `surfaceless`.
//
// The renderer's Context (context.h) holds one; nothing else makes them.
//
// Threading: one GL context per thread. A context is current on at most one
// thread at a time; for parallel runs give each thread its own context (and
// its own render::Context). Only OpenGL 3.3 core features are used, so
// softpipe and older drivers work too.
#pragma once

#include <memory>
#include <string>

namespace lavender::render {

enum class DeviceChoice { kAuto, kHardware, kSoftware, kSurfaceless };

// Parses `auto|hardware|software|surfaceless`; throws InputError otherwise.
DeviceChoice parse_device_choice(const std::string& text);
// LAVENDER_EGL_DEVICE, or kAuto when it is unset or empty.
DeviceChoice device_choice_from_env();

// Whether this process, or the one it was forked from, has started EGL.
// Mesa's EGL does not survive fork: a child of a process that started it
// cannot start it again (its driver's threads stayed in the parent), so an
// EglContext made there throws a std::runtime_error that says so, instead of
// hanging. Fork first, then render; or start the child afresh (exec, spawn).
bool egl_started();

struct ContextInfo {
  std::string platform;   // "device" or "surfaceless"
  std::string device;     // e.g. "hardware (EGL_NV_device_cuda)", "software (Mesa)"
  std::string vendor;     // GL_VENDOR
  std::string renderer;   // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;    // GL_VERSION
};

class EglContext {
 public:
  // Creates the display and an OpenGL 3.3 core context and makes it current
  // on the calling thread. Throws std::runtime_error with what failed (no
  // EGL device, no config, no context) and what was asked for.
  explicit EglContext(DeviceChoice choice = device_choice_from_env());
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes this context current on the calling thread (a no-op when it is).
  void make_current();
  const ContextInfo& info() const { return info_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  ContextInfo info_;
};

}  // namespace lavender::render
