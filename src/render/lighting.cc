// The lighting schedule (lighting.h) and the terms the shaders take from it
// (light_terms.h). Threading: pure functions.
#include "lavender/render/lighting.h"

#include <algorithm>
#include <cmath>

#include "light_terms.h"
#include "projection.h"

namespace lavender::render {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

double lerp(double a, double b, double t) { return a + (b - a) * t; }

// A keyframe value, or the base value where the keyframe leaves it out.
double value_or(double keyed, double base) { return std::isnan(keyed) ? base : keyed; }

// Azimuths interpolate the short way round.
double lerp_angle_deg(double a, double b, double t) {
  const double d = std::remainder(b - a, 360.0);
  return a + d * t;
}

}  // namespace

void LightingParams::validate(const config::Checker& c) const {
  for (std::size_t i = 1; i < schedule.size(); ++i) {
    if (!(schedule[i].time_s > schedule[i - 1].time_s)) {
      c.fail("schedule[" + std::to_string(i) + "].time_s", "must be > the previous keyframe's time_s",
             schedule[i].time_s);
    }
  }
  for (std::size_t i = 0; i < sky_colour.size(); ++i) {
    if (sky_colour[i] < 0) c.fail("sky_colour[" + std::to_string(i) + "]", "must be >= 0", sky_colour[i]);
  }
}

Lighting LightingParams::at(double time_s) const {
  // The base values as a keyframe, then the schedule's keyframes around t.
  LightingKeyframe now{time_s, sun_elevation_deg, sun_azimuth_deg, sun_strength, ambient, cloud_cover};
  auto filled = [this](const LightingKeyframe& k) {
    return LightingKeyframe{k.time_s,
                            value_or(k.sun_elevation_deg, sun_elevation_deg),
                            value_or(k.sun_azimuth_deg, sun_azimuth_deg),
                            value_or(k.sun_strength, sun_strength),
                            value_or(k.ambient, ambient),
                            value_or(k.cloud_cover, cloud_cover)};
  };
  if (!schedule.empty()) {
    std::size_t next = 0;
    while (next < schedule.size() && schedule[next].time_s <= time_s) ++next;
    if (next == 0) {
      now = filled(schedule.front());
    } else if (next == schedule.size()) {
      now = filled(schedule.back());
    } else {
      const LightingKeyframe a = filled(schedule[next - 1]);
      const LightingKeyframe b = filled(schedule[next]);
      const double t = (time_s - a.time_s) / (b.time_s - a.time_s);
      now.sun_elevation_deg = lerp(a.sun_elevation_deg, b.sun_elevation_deg, t);
      now.sun_azimuth_deg = lerp_angle_deg(a.sun_azimuth_deg, b.sun_azimuth_deg, t);
      now.sun_strength = lerp(a.sun_strength, b.sun_strength, t);
      now.ambient = lerp(a.ambient, b.ambient, t);
      now.cloud_cover = lerp(a.cloud_cover, b.cloud_cover, t);
    }
  }
  Lighting out;
  const double el = now.sun_elevation_deg * kDegToRad;
  const double az = now.sun_azimuth_deg * kDegToRad;
  out.sun_direction = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  out.sun_strength = now.sun_strength;
  out.ambient = now.ambient;
  out.cloud_cover = now.cloud_cover;
  out.sky_colour = Eigen::Vector3f(static_cast<float>(sky_colour[0]), static_cast<float>(sky_colour[1]),
                                   static_cast<float>(sky_colour[2]));
  out.shadows = shadows;
  return out;
}

LightTerms light_terms(const Lighting& lighting) {
  LightTerms t;
  // Direct sun dimmed by clouds, its share returned as diffuse fill.
  t.sun = lighting.sun_direction.normalized();
  const double sun_up = std::max(0.0, t.sun.z());
  t.direct = t.sun.z() > 0 ? lighting.sun_strength * (1.0 - 0.9 * lighting.cloud_cover) : 0.0;
  t.diffuse = lighting.ambient + 0.6 * lighting.sun_strength * 0.9 * lighting.cloud_cover * sun_up;
  const Eigen::Vector3f sky = lighting.sky_colour;
  const Eigen::Vector3f grey = Eigen::Vector3f::Constant(sky.mean() * 0.5f + 0.35f);
  const float cloud = static_cast<float>(lighting.cloud_cover);
  t.zenith = sky * (1 - cloud) + grey * cloud;
  t.horizon = (t.zenith * 0.4f + Eigen::Vector3f(0.85f, 0.88f, 0.92f) * 0.6f) * (0.6f + 0.4f * cloud);
  // Fill light takes the sky's hue, half way to white.
  const Eigen::Vector3f fill_hue = (t.zenith / std::max(t.zenith.mean(), 1e-3f) + Eigen::Vector3f::Ones()) * 0.5f;
  t.fill = fill_hue * static_cast<float>(t.diffuse);
  t.bounce = Eigen::Vector3f(0.25f, 0.2f, 0.15f) * static_cast<float>(t.diffuse + t.direct * sun_up);
  t.sun_colour = Eigen::Vector3f(1.0f, 0.97f, 0.9f) * static_cast<float>(t.direct);
  t.glow = Eigen::Vector3f(1.0f, 0.95f, 0.85f) * static_cast<float>(t.direct);
  t.shadows = lighting.shadows && t.direct > 0 && t.sun.z() > 0.05;
  return t;
}

ShadowPlacement place_shadow_map(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward_axis,
                                 const Eigen::Vector3d& sun, double extent_m) {
  Eigen::Vector3d forward(forward_axis.x(), forward_axis.y(), 0);
  forward = forward.norm() > 1e-6 ? forward.normalized() : Eigen::Vector3d::UnitX();
  const double half = extent_m / 2;
  const Eigen::Vector3d ahead = eye + forward * (half * 0.7);
  ShadowPlacement out;
  out.cell = Eigen::Vector2d(std::round(ahead.x()), std::round(ahead.y()));
  const Eigen::Vector3d centre(out.cell.x(), out.cell.y(), 0.0);  // z = 0 is the field's mean ground
  // Light frame: z towards the sun.
  const Eigen::Vector3d lz = sun;
  const Eigen::Vector3d lx = (std::abs(lz.z()) < 0.99 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX()).cross(lz).normalized();
  const Eigen::Vector3d ly = lz.cross(lx);
  Eigen::Matrix3d r;
  r.row(0) = lx.transpose();
  r.row(1) = ly.transpose();
  r.row(2) = lz.transpose();
  const double reach = 20.0;  // metres along the sun ray either side of the centre
  Eigen::Matrix4d light_view = Eigen::Matrix4d::Identity();
  light_view.topLeftCorner<3, 3>() = r;
  light_view.topRightCorner<3, 1>() = -(r * centre) - Eigen::Vector3d(0, 0, reach);
  out.light_view_proj = orthographic(half, 0.0, 2 * reach) * light_view;
  out.bias = 0.02 / (2 * reach);  // 2 cm, in depth units
  return out;
}

}  // namespace lavender::render
