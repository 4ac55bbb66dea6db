// Context (context.h): the EGL context and the programs it compiles.
// Threading: as context.h says.
#include "lavender/render/context.h"

#include "gl_objects.h"
#include "shaders.h"

namespace lavender::render {

namespace {

using namespace shaders;
constexpr auto kColours = std::size_t(PartStyle::kColours), kTextured = std::size_t(PartStyle::kTextured),
               kCut = std::size_t(PartStyle::kCutout);

SceneProgram scene_program(ShaderPieces vertex, ShaderPieces fragment, const char* name) {
  SceneProgram p;
  p.id = link_program(vertex, fragment, name);
  auto at = [&](const char* uniform) { return glGetUniformLocation(p.id, uniform); };
  p.view_proj = at("u_view_proj");
  p.label = at("u_label");
  p.base = at("u_base");
  p.cutoff = at("u_cutoff");
  p.light_view_proj = at("u_light_view_proj");
  p.sun_dir = at("u_sun_dir");
  p.sun_colour = at("u_sun_colour");
  p.fill_colour = at("u_fill_colour");
  p.bounce_colour = at("u_bounce_colour");
  p.haze_colour = at("u_haze_colour");
  p.camera = at("u_camera");
  p.exposure = at("u_exposure");
  p.use_shadow = at("u_use_shadow");
  p.shadow_bias = at("u_shadow_bias");
  p.shadow = at("u_shadow");
  if (p.base >= 0) {
    glUseProgram(p.id);
    glUniform1i(p.base, 1);
  }
  return p;
}

}  // namespace

Programs::Programs() {
  static_assert(kColours == 0 && kTextured == 1 && kCut == 2);
  lit = {scene_program({kVersion, kScenePlace, kSceneLight, kEncodeSrgb, kSceneVertex}, {kVersion, kSceneFragment},
                       "scene"),
         scene_program({kVersion, kScenePlace, kSceneLight, kTexturedVertex},
                       {kVersion, kBaseColour, kEncodeSrgb, kTexturedFragment}, "textured scene"),
         scene_program({kVersion, kCutout, kScenePlace, kSceneLight, kTexturedVertex},
                       {kVersion, kCutout, kBaseColour, kEncodeSrgb, kTexturedFragment}, "cut-out scene")};
  labels[kColours] = labels[kTextured] =
      scene_program({kVersion, kScenePlace, kPlaceVertex}, {kVersion, kLabelFragment}, "labels");
  labels[kCut] = scene_program({kVersion, kCutout, kScenePlace, kPlaceVertex},
                            {kVersion, kCutout, kBaseColour, kLabelFragment}, "cut-out labels");
  shadow[kColours] = shadow[kTextured] =
      scene_program({kVersion, kScenePlace, kPlaceVertex}, {kVersion, kShadowFragment}, "shadow");
  shadow[kCut] = scene_program({kVersion, kCutout, kScenePlace, kPlaceVertex},
                            {kVersion, kCutout, kBaseColour, kShadowFragment}, "cut-out shadow");
  sky = link_program({kVersion, kSkyVertex}, {kVersion, kEncodeSrgb, kSkyFragment}, "sky");
  auto at = [&](const char* name) { return glGetUniformLocation(sky, name); };
  k_forward = at("u_forward");
  k_right = at("u_right");
  k_up = at("u_up");
  k_zenith = at("u_zenith");
  k_horizon = at("u_horizon");
  k_sun_dir = at("u_sun_dir");
  k_sun_glow = at("u_sun_glow");
  k_exposure = at("u_exposure");
  glGenVertexArrays(1, &empty_vao);
  check_gl("program set-up");
}

Programs::~Programs() {
  glDeleteVertexArrays(1, &empty_vao);
  // kTextured shares kColours' program outside the lit pass.
  for (const PassPrograms* pass : {&lit, &labels, &shadow}) {
    for (std::size_t style = 0; style < pass->size(); ++style) {
      if (style != kTextured || pass == &lit) glDeleteProgram((*pass)[style].id);
    }
  }
  glDeleteProgram(sky);
}

Context::Context(DeviceChoice device) : egl_(device), programs_(std::make_unique<Programs>()) {}

Context::~Context() {
  // GL objects belong to this context: make it current before deleting them.
  egl_.make_current();
  programs_.reset();
}

}  // namespace lavender::render
