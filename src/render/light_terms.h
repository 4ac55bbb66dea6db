// What the shaders take from a Lighting (lighting.h): the sun's direct light
// dimmed by clouds, the sky's fill and the ground's bounce, the sky's zenith
// and horizon colours, and where the sun's shadow map lies. Computed on the
// CPU once a frame (implemented in lighting.cc).
// Private to src/render/; no GL.
// Threading: pure functions.
#pragma once

#include <Eigen/Core>

#include "lavender/render/lighting.h"

namespace lavender::render {

struct LightTerms {
  Eigen::Vector3d sun{0, 0, 1};  // unit, from the ground towards the sun
  double direct = 0;             // direct irradiance left by the clouds; 0 with the sun down
  double diffuse = 0;            // the sky's fill: ambient plus what the clouds scatter
  Eigen::Vector3f sun_colour = Eigen::Vector3f::Zero();  // direct light, slightly warm
  Eigen::Vector3f fill = Eigen::Vector3f::Zero();        // sky fill, the sky's hue half way to white
  Eigen::Vector3f bounce = Eigen::Vector3f::Zero();      // light from the soil below
  Eigen::Vector3f zenith = Eigen::Vector3f::Zero();      // the sky overhead, greyed by clouds
  Eigen::Vector3f horizon = Eigen::Vector3f::Zero();     // the sky at the horizon, and the haze
  Eigen::Vector3f glow = Eigen::Vector3f::Zero();        // the sky round the sun
  bool shadows = false;  // the sun casts shadows: asked for, above 0.05 (about 3 deg), not all clouded
};

LightTerms light_terms(const Lighting& lighting);

// The shadow map covers a square of ground ahead of the camera, centred on a
// 1 m grid so that it can be kept while the camera moves within a cell.
struct ShadowPlacement {
  Eigen::Vector2d cell{0, 0};  // the square's centre, whole metres
  Eigen::Matrix4d light_view_proj = Eigen::Matrix4d::Identity();  // world to the map's clip space
  double bias = 0;             // 2 cm, in the map's depth units
};

// For a camera at `eye` looking along `forward` (its optical axis; only the
// ground direction counts), a sun towards `sun` (unit) and a square of side
// `extent_m`: the square's centre is 0.35 extent ahead, rounded to the grid,
// and the map reaches 20 m along the sun's rays either side of the ground.
ShadowPlacement place_shadow_map(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward, const Eigen::Vector3d& sun,
                                 double extent_m);

}  // namespace lavender::render
