// EglContext (egl_context.h): the device choice, the display and one
// OpenGL 3.3 core context. Threading: as egl_context.h says.
// epoxy's headers must come before EGL's own: it resolves their entry points.
#include <epoxy/gl.h>
#include <epoxy/egl.h>

#include "lavender/render/egl_context.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "lavender/common/error.h"

namespace lavender::render {

DeviceChoice parse_device_choice(const std::string& text) {
  if (text.empty() || text == "auto") return DeviceChoice::kAuto;
  if (text == "hardware") return DeviceChoice::kHardware;
  if (text == "software") return DeviceChoice::kSoftware;
  if (text == "surfaceless") return DeviceChoice::kSurfaceless;
  throw InputError("LAVENDER_EGL_DEVICE: must be one of auto, hardware, software, surfaceless, got \"" +
                   text + "\"");
}

DeviceChoice device_choice_from_env() {
  const char* value = std::getenv("LAVENDER_EGL_DEVICE");
  return parse_device_choice(value == nullptr ? "" : value);
}

struct EglContext::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

namespace {

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

std::string egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(code);
  }
}

struct Candidate {
  EGLenum platform;
  void* native;           // the EGLDeviceEXT, or EGL_DEFAULT_DISPLAY
  std::string platform_name;
  std::string device_name;
};

// Every way to reach a GL implementation, in the order `choice` prefers.
std::vector<Candidate> candidates(DeviceChoice choice, std::string& notes) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::vector<Candidate> hardware, software, surfaceless;
  if (has_extension(client, "EGL_EXT_device_enumeration") && has_extension(client, "EGL_EXT_platform_device")) {
    EGLint count = 0;
    eglQueryDevicesEXT(0, nullptr, &count);
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
    if (count > 0) eglQueryDevicesEXT(count, devices.data(), &count);
    for (EGLDeviceEXT device : devices) {
      const char* ext = eglQueryDeviceStringEXT(device, EGL_EXTENSIONS);
      if (has_extension(ext, "EGL_MESA_device_software")) {
        software.push_back({EGL_PLATFORM_DEVICE_EXT, device, "device", "software (Mesa)"});
      } else {
        // NVIDIA first among hardware devices: it is the one CUDA machines carry.
        const bool nvidia = has_extension(ext, "EGL_NV_device_cuda");
        Candidate c{EGL_PLATFORM_DEVICE_EXT, device, "device",
                    nvidia ? "hardware (EGL_NV_device_cuda)" : "hardware"};
        if (nvidia) {
          hardware.insert(hardware.begin(), c);
        } else {
          hardware.push_back(c);
        }
      }
    }
  } else {
    notes += " no EGL_EXT_device_enumeration/EGL_EXT_platform_device;";
  }
  if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
    surfaceless.push_back({EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "surfaceless", "surfaceless (Mesa)"});
  } else {
    notes += " no EGL_MESA_platform_surfaceless;";
  }
  std::vector<Candidate> out;
  auto add = [&out](const std::vector<Candidate>& v) { out.insert(out.end(), v.begin(), v.end()); };
  switch (choice) {
    case DeviceChoice::kAuto: add(hardware), add(software), add(surfaceless); break;
    case DeviceChoice::kHardware: add(hardware); break;
    case DeviceChoice::kSoftware: add(software); break;
    case DeviceChoice::kSurfaceless: add(surfaceless); break;
  }
  return out;
}

// The process that started EGL first (0: none), inherited across fork.
pid_t egl_started_by = 0;

// Tries one candidate; returns an empty string on success, else what failed.
std::string try_create(const Candidate& c, EGLDisplay& display, EGLContext& context) {
  display = eglGetPlatformDisplayEXT(c.platform, c.native, nullptr);
  if (display == EGL_NO_DISPLAY) return "eglGetPlatformDisplayEXT: " + egl_error_name(eglGetError());
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) return "eglInitialize: " + egl_error_name(eglGetError());
  if (egl_started_by == 0) egl_started_by = ::getpid();
  if (!has_extension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    return "no EGL_KHR_surfaceless_context";
  }
  // EGL_SURFACE_TYPE defaults to window, for which a headless display has no
  // config; we never draw to the surface anyway.
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (eglChooseConfig(display, config_attribs, &config, 1, &configs) != EGL_TRUE || configs < 1) {
    return "eglChooseConfig: no config with EGL_PBUFFER_BIT and EGL_OPENGL_BIT";
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) return "eglBindAPI(EGL_OPENGL_API): " + egl_error_name(eglGetError());
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) return "eglCreateContext(OpenGL 3.3 core): " + egl_error_name(eglGetError());
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    const std::string error = egl_error_name(eglGetError());
    eglDestroyContext(display, context);
    context = EGL_NO_CONTEXT;
    return "eglMakeCurrent: " + error;
  }
  return "";
}

const char* choice_name(DeviceChoice choice) {
  switch (choice) {
    case DeviceChoice::kAuto: return "auto";
    case DeviceChoice::kHardware: return "hardware";
    case DeviceChoice::kSoftware: return "software";
    case DeviceChoice::kSurfaceless: return "surfaceless";
  }
  return "?";
}

std::string gl_string(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s == nullptr ? "" : s;
}

}  // namespace

bool egl_started() { return egl_started_by != 0; }

EglContext::EglContext(DeviceChoice choice) : state_(std::make_unique<State>()) {
  if (egl_started_by != 0 && egl_started_by != ::getpid()) {
    throw std::runtime_error("EGL: this process was forked from process " + std::to_string(egl_started_by) +
                             ", which had started EGL; Mesa's EGL does not survive fork: start the renderer only "
                             "after forking, or start the process afresh (multiprocessing's spawn)");
  }
  std::string notes;
  const std::vector<Candidate> list = candidates(choice, notes);
  std::string failures;
  for (const Candidate& c : list) {
    const std::string error = try_create(c, state_->display, state_->context);
    if (error.empty()) {
      info_.platform = c.platform_name;
      info_.device = c.device_name;
      break;
    }
    failures += " " + c.device_name + ": " + error + ";";
  }
  if (state_->context == EGL_NO_CONTEXT) {
    throw std::runtime_error(std::string("EGL: could not create an OpenGL 3.3 context (LAVENDER_EGL_DEVICE=") +
                             choice_name(choice) + "):" + (list.empty() ? " no matching EGL device;" : "") +
                             failures + notes);
  }
  info_.vendor = gl_string(GL_VENDOR);
  info_.renderer = gl_string(GL_RENDERER);
  info_.version = gl_string(GL_VERSION);
  if (epoxy_gl_version() < 33) {
    eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(state_->display, state_->context);
    throw std::runtime_error("EGL: " + info_.renderer + " gives OpenGL " + info_.version + ", 3.3 is needed");
  }
}

EglContext::~EglContext() {
  if (state_->context == EGL_NO_CONTEXT) return;
  if (eglGetCurrentContext() == state_->context) {
    eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(state_->display, state_->context);
  // No eglTerminate: a device's EGLDisplay is one per process and shared by
  // every context on it, so terminating it would break other live contexts.
}

void EglContext::make_current() {
  if (eglGetCurrentContext() == state_->context) return;
  eglBindAPI(EGL_OPENGL_API);  // the bound API is per thread
  if (eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context) != EGL_TRUE) {
    throw std::runtime_error("EGL: eglMakeCurrent: " + egl_error_name(eglGetError()) +
                             " (is the context current on another thread?)");
  }
}

}  // namespace lavender::render
