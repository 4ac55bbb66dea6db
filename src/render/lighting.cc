#include "lavender/render/lighting.h"

#include <cmath>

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

}  // namespace lavender::render
