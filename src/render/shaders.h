// GLSL 3.30 core sources of the renderer's programs: the lit scene, depth and
// labels only, the shadow map, and the sky (private to src/render/; compiled
// by Context, context.cc). A program's shader is a list of these pieces,
// kVersion first; kCutout after it makes a program's cut-out variant, which
// discards the fragments where a part's texture is transparent (an
// alpha-tested leaf), so that colour, labels, depth and shadows agree.
// Threading: constants.
#pragma once

namespace lavender::render::shaders {

inline constexpr const char* kVersion = "#version 330 core\n";
inline constexpr const char* kCutout = "#define CUTOUT\n";

// Terrain, plants and weeds. Instance attributes place, turn, scale and tint
// a model; the terrain draws with them disabled (identity constants).
//
// Every program that draws the scene places vertices with kScenePlace, and
// gl_Position is invariant: the depth-and-labels program and the full one
// give the same depth bit for bit.
inline constexpr const char* kScenePlace = R"(
layout(location = 0) in vec3 a_position;
layout(location = 3) in vec4 i_position_scale;
layout(location = 4) in vec4 i_cos_sin;
uniform mat4 u_view_proj;
invariant gl_Position;
vec3 place() {
  vec2 cs = i_cos_sin.xy;
  vec3 p = a_position * i_position_scale.w;
  return vec3(cs.x * p.x - cs.y * p.y, cs.y * p.x + cs.x * p.y, p.z) + i_position_scale.xyz;
}
)";

// Position only: the depth-and-labels pass and the shadow map; their
// cut-out variants pass the texture coordinates on.
inline constexpr const char* kPlaceVertex = R"(
#ifdef CUTOUT
layout(location = 6) in vec2 a_uv;
out vec2 v_uv;
#endif
void main() {
#ifdef CUTOUT
  v_uv = a_uv;
#endif
  gl_Position = u_view_proj * vec4(place(), 1.0);
}
)";

inline constexpr const char* kEncodeSrgb = R"(
vec3 encode_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
)";

// Lit per vertex, shadow look-up included: on llvmpipe the fragment shader
// runs for every covered pixel of every layer of foliage, and moving the
// lighting out of it, and keeping one varying, makes each of the many small
// foliage triangles cheaper. Foliage is two-sided: a normal facing away from
// the camera is turned towards it. Vertex colours arrive linear (decoded
// from sRGB once, at upload).
inline constexpr const char* kSceneLight = R"(
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
layout(location = 5) in vec4 i_tint;
uniform mat4 u_light_view_proj;
uniform vec3 u_sun_dir;
uniform vec3 u_sun_colour;      // direct irradiance, clouds applied
uniform vec3 u_fill_colour;     // sky light on an upward surface
uniform vec3 u_bounce_colour;   // light from the ground on a downward surface
uniform vec3 u_haze_colour;
uniform vec3 u_camera;
uniform float u_exposure;
uniform int u_use_shadow;
uniform float u_shadow_bias;    // in shadow-map depth units
uniform sampler2DShadow u_shadow;
// Places the vertex (gl_Position) and lights it: its albedo times the light
// (rgb, linear) and its haze (a).
vec4 lit_vertex() {
  vec3 world = place();
  vec2 cs = i_cos_sin.xy;
  vec3 n = normalize(vec3(cs.x * a_normal.x - cs.y * a_normal.y, cs.y * a_normal.x + cs.x * a_normal.y, a_normal.z));
  float lit = 1.0;
  if (u_use_shadow == 1) {
    vec4 l = u_light_view_proj * vec4(world, 1.0);
    vec3 s = l.xyz / l.w * 0.5 + 0.5;
    if (all(greaterThan(s, vec3(0.0))) && all(lessThan(s, vec3(1.0)))) {
      lit = texture(u_shadow, vec3(s.xy, s.z - u_shadow_bias));
    }
  }
  // Aerial haze, so that the far rows fade as they do outdoors.
  float haze = 1.0 - exp(-distance(world, u_camera) / 250.0);
  if (dot(n, u_camera - world) < 0.0) n = -n;
  float direct = max(dot(n, u_sun_dir), 0.0) * lit;
  float up = 0.5 + 0.5 * n.z;
  vec3 light = u_sun_colour * direct + u_fill_colour * up + u_bounce_colour * (1.0 - up);
  gl_Position = u_view_proj * vec4(world, 1.0);
  return vec4(a_colour * i_tint.rgb * light, haze);
}
)";

// Vertex colours only: the whole colour per vertex.
inline constexpr const char* kSceneVertex = R"(
out vec3 v_colour;              // sRGB-encoded
void main() {
  vec4 lit = lit_vertex();
  v_colour = encode_srgb(mix(lit.rgb, u_haze_colour, lit.a) * u_exposure);
}
)";

// Textured: the light stays per vertex (one varying and the texture
// coordinates); the fragment multiplies the texel in.
inline constexpr const char* kTexturedVertex = R"(
layout(location = 6) in vec2 a_uv;
out vec4 v_light;               // albedo times light (rgb), haze (a)
out vec2 v_uv;
void main() {
  v_light = lit_vertex();
  v_uv = a_uv;
}
)";

inline constexpr const char* kSceneFragment = R"(
in vec3 v_colour;
uniform uint u_label;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out uint o_label;
void main() {
  o_colour = vec4(v_colour, 1.0);
  o_label = u_label;
}
)";

// The base-colour texel of a textured part; a cut-out's transparent
// fragments are discarded. The texture is sRGB: texels come back linear,
// mipmaps averaged in linear light.
inline constexpr const char* kBaseColour = R"(
in vec2 v_uv;
uniform sampler2D u_base;
uniform float u_cutoff;
vec4 base_colour() {
  vec4 t = texture(u_base, v_uv);
#ifdef CUTOUT
  if (t.a < u_cutoff) discard;
#endif
  return t;
}
)";

inline constexpr const char* kTexturedFragment = R"(
in vec4 v_light;
uniform vec3 u_haze_colour;
uniform float u_exposure;
uniform uint u_label;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out uint o_label;
void main() {
  vec3 c = base_colour().rgb * v_light.rgb;
  o_colour = vec4(encode_srgb(mix(c, u_haze_colour, v_light.a) * u_exposure), 1.0);
  o_label = u_label;
}
)";

// Labels only: the depth-and-labels pass (no colour attachment drawn).
inline constexpr const char* kLabelFragment = R"(
uniform uint u_label;
layout(location = 1) out uint o_label;
void main() {
#ifdef CUTOUT
  base_colour();
#endif
  o_label = u_label;
}
)";

// Depth only, from the sun.
inline constexpr const char* kShadowFragment = R"(
void main() {
#ifdef CUTOUT
  base_colour();
#endif
}
)";

// The sky: a full-screen triangle on the far plane, drawn last where nothing
// else was.
inline constexpr const char* kSkyVertex = R"(
out vec2 v_ndc;
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  v_ndc = p;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

inline constexpr const char* kSkyFragment = R"(
in vec2 v_ndc;
uniform vec3 u_forward;  // camera axes in the world, scaled by the tangents of the half fields of view
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec3 u_zenith;
uniform vec3 u_horizon;
uniform vec3 u_sun_dir;
uniform vec3 u_sun_glow;
uniform float u_exposure;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out uint o_label;
void main() {
  vec3 d = normalize(u_forward + v_ndc.x * u_right + v_ndc.y * u_up);
  float e = max(d.z, 0.0);
  vec3 c = mix(u_horizon, u_zenith, sqrt(e));
  float s = max(dot(d, u_sun_dir), 0.0);
  c += u_sun_glow * (pow(s, 400.0) * 8.0 + pow(s, 12.0) * 0.25);
  o_colour = vec4(encode_srgb(c * u_exposure), 1.0);
  o_label = 0u;
}
)";

}  // namespace lavender::render::shaders
