// Context (context.h): the EGL context and the programs it compiles.
// Threading: as context.h says.
#include "lavender/render/context.h"

#include "gl_objects.h"
#include "shaders.h"

namespace lavender::render {

Programs::Programs() {
  scene = link_program(shaders::kScenePlace, shaders::kSceneVertex, shaders::kSceneFragment, "scene");
  labels_only = link_program(shaders::kScenePlace, shaders::kPlaceVertex, shaders::kLabelFragment, "labels");
  shadow = link_program(shaders::kScenePlace, shaders::kPlaceVertex, shaders::kShadowFragment, "shadow");
  sky = link_program(nullptr, shaders::kSkyVertex, shaders::kSkyFragment, "sky");
  auto at = [](GLuint p, const char* name) { return glGetUniformLocation(p, name); };
  u_view_proj = at(scene, "u_view_proj");
  u_light_view_proj = at(scene, "u_light_view_proj");
  u_label = at(scene, "u_label");
  u_sun_dir = at(scene, "u_sun_dir");
  u_sun_colour = at(scene, "u_sun_colour");
  u_fill_colour = at(scene, "u_fill_colour");
  u_bounce_colour = at(scene, "u_bounce_colour");
  u_haze_colour = at(scene, "u_haze_colour");
  u_camera = at(scene, "u_camera");
  u_exposure = at(scene, "u_exposure");
  u_use_shadow = at(scene, "u_use_shadow");
  u_shadow_bias = at(scene, "u_shadow_bias");
  u_shadow = at(scene, "u_shadow");
  s_view_proj = at(shadow, "u_view_proj");
  l_view_proj = at(labels_only, "u_view_proj");
  l_label = at(labels_only, "u_label");
  k_forward = at(sky, "u_forward");
  k_right = at(sky, "u_right");
  k_up = at(sky, "u_up");
  k_zenith = at(sky, "u_zenith");
  k_horizon = at(sky, "u_horizon");
  k_sun_dir = at(sky, "u_sun_dir");
  k_sun_glow = at(sky, "u_sun_glow");
  k_exposure = at(sky, "u_exposure");
  glGenVertexArrays(1, &empty_vao);
  check_gl("program set-up");
}

Programs::~Programs() {
  glDeleteVertexArrays(1, &empty_vao);
  glDeleteProgram(scene);
  glDeleteProgram(shadow);
  glDeleteProgram(labels_only);
  glDeleteProgram(sky);
}

Context::Context(DeviceChoice device) : egl_(device), programs_(std::make_unique<Programs>()) {}

Context::~Context() {
  // GL objects belong to this context: make it current before deleting them.
  egl_.make_current();
  programs_.reset();
}

}  // namespace lavender::render
