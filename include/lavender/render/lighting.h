// Lighting of the scene: the sun (direction, strength, shadows), the sky's
// colour and fill light, and cloud cover, which moves light from the direct
// sun into the diffuse sky. A schedule of keyframes changes it over a run
// (the paper's real-world failures came from cloudy turning to full sun).
// Keys are the config keys under `lighting.`.
// Threading: plain values and pure functions.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "lavender/config/visit.h"

namespace lavender::render {

// One point of the schedule. A value left out (NaN, null in JSON) keeps the
// base value of LightingParams.
struct LightingKeyframe {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double time_s = 0;
  double sun_elevation_deg = kUnset;
  double sun_azimuth_deg = kUnset;
  double sun_strength = kUnset;
  double ambient = kUnset;
  double cloud_cover = kUnset;

  template <class V>
  void visit(V& v) {
    v("time_s", time_s, config::non_negative());
    v("sun_elevation_deg", sun_elevation_deg, config::in_range(-90, 90));
    v("sun_azimuth_deg", sun_azimuth_deg);
    v("sun_strength", sun_strength, config::non_negative());
    v("ambient", ambient, config::non_negative());
    v("cloud_cover", cloud_cover, config::in_range(0, 1));
  }
};

// The lighting at one instant, as the renderer uses it.
struct Lighting {
  Eigen::Vector3d sun_direction{0, 0, 1};  // unit, world frame, from the ground towards the sun
  double sun_strength = 1.6;               // direct irradiance on a surface facing a clear sun
  double ambient = 0.4;                    // sky fill on an upward surface
  double cloud_cover = 0.0;                // 0 clear .. 1 overcast
  Eigen::Vector3f sky_colour{0.30f, 0.50f, 0.90f};  // linear RGB at the zenith of a clear sky
  bool shadows = true;
};

struct LightingParams {
  double sun_elevation_deg = 45;   // above the horizon
  double sun_azimuth_deg = 135;    // counter-clockwise from the world's +x (the rows' direction)
  // A clear sun gives about four times the sky's light on the ground; with
  // exposure 1 sunlit soil lands in the upper half of the 8-bit range.
  double sun_strength = 1.6;
  double ambient = 0.4;
  double cloud_cover = 0.2;
  std::vector<double> sky_colour = {0.30, 0.50, 0.90};  // linear RGB, zenith
  bool shadows = true;
  std::vector<LightingKeyframe> schedule;  // time_s strictly increasing; empty = constant

  template <class V>
  void visit(V& v) {
    v("sun_elevation_deg", sun_elevation_deg, config::in_range(-90, 90));
    v("sun_azimuth_deg", sun_azimuth_deg);
    v("sun_strength", sun_strength, config::non_negative());
    v("ambient", ambient, config::non_negative());
    v("cloud_cover", cloud_cover, config::in_range(0, 1));
    v("sky_colour", sky_colour, config::size_is(3));
    v("shadows", shadows);
    v("schedule", schedule);
  }
  void validate(const config::Checker& c) const;

  // The lighting at time t: keyframes interpolated linearly (azimuth the
  // short way round), held before the first and after the last.
  Lighting at(double time_s) const;
};

}  // namespace lavender::render
