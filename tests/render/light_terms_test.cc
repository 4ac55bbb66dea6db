// The terms the shaders take from a Lighting, and the shadow map's placement
// (src/render/light_terms.h), worked out by hand.
#include "../../src/render/light_terms.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace lavender::render {
namespace {

Lighting sun_at(double elevation_deg, double cloud_cover) {
  LightingParams p;
  p.sun_elevation_deg = elevation_deg;
  p.sun_azimuth_deg = 0;
  p.cloud_cover = cloud_cover;
  return p.at(0);  // strength 1.6, ambient 0.4, sky (0.3, 0.5, 0.9)
}

TEST(LightTerms, ClearSunOverhead) {
  const LightTerms t = light_terms(sun_at(90, 0));
  EXPECT_NEAR(t.direct, 1.6, 1e-12);
  EXPECT_NEAR(t.diffuse, 0.4, 1e-12);  // no clouds: the ambient alone
  EXPECT_TRUE(t.sun_colour.isApprox(Eigen::Vector3f(1.6f, 1.552f, 1.44f), 1e-6f));
  EXPECT_TRUE(t.zenith.isApprox(Eigen::Vector3f(0.3f, 0.5f, 0.9f), 1e-6f));
  // (0.4 zenith + 0.6 (0.85, 0.88, 0.92)) x 0.6
  EXPECT_TRUE(t.horizon.isApprox(Eigen::Vector3f(0.378f, 0.4368f, 0.5472f), 1e-5f));
  // The sky's hue half way to white, times the diffuse 0.4: mean 0.5667.
  EXPECT_TRUE(t.fill.isApprox(Eigen::Vector3f(0.30588f, 0.37647f, 0.51765f), 1e-4f));
  // Soil's bounce of the ambient and the direct light: (0.25, 0.2, 0.15) x 2.0.
  EXPECT_TRUE(t.bounce.isApprox(Eigen::Vector3f(0.5f, 0.4f, 0.3f), 1e-6f));
  EXPECT_TRUE(t.shadows);
}

TEST(LightTerms, OvercastMovesTheSunIntoTheSky) {
  // Full cloud at 30 deg: a tenth of the sun is left direct (0.16), and
  // 0.6 x 1.6 x 0.9 x sin 30 deg = 0.432 joins the ambient: 0.832. The sky
  // is grey: 0.5667 / 2 + 0.35 = 0.6333 everywhere.
  const LightTerms t = light_terms(sun_at(30, 1));
  EXPECT_NEAR(t.direct, 0.16, 1e-12);
  EXPECT_NEAR(t.diffuse, 0.832, 1e-12);
  EXPECT_TRUE(t.zenith.isApprox(Eigen::Vector3f::Constant(0.63333f), 1e-5f));
  EXPECT_TRUE(t.fill.isApprox(Eigen::Vector3f::Constant(0.832f), 1e-5f));  // grey: white fill
  EXPECT_TRUE(t.shadows);  // still a sun: faint shadows
}

TEST(LightTerms, NoShadowsFromASunBelowOrAtTheHorizon) {
  const LightTerms below = light_terms(sun_at(-5, 0));
  EXPECT_EQ(below.direct, 0.0);
  EXPECT_NEAR(below.diffuse, 0.4, 1e-12);
  EXPECT_FALSE(below.shadows);
  // 2 deg up: sin 2 deg = 0.035, under the 0.05 threshold.
  const LightTerms grazing = light_terms(sun_at(2, 0));
  EXPECT_GT(grazing.direct, 0.0);
  EXPECT_FALSE(grazing.shadows);
  Lighting off = sun_at(45, 0);
  off.shadows = false;
  EXPECT_FALSE(light_terms(off).shadows);
}

// A world point in the map's clip space.
Eigen::Vector3d clip(const ShadowPlacement& s, const Eigen::Vector3d& p) {
  return (s.light_view_proj * p.homogeneous()).head<3>();
}

TEST(ShadowPlacement, TenMetresAheadOnTheMetreGrid) {
  // A camera at (3.2, 1.4) looking along +x (pitched down: only the ground
  // direction counts): the square's centre is 3.5 m ahead, (6.7, 1.4),
  // rounded to (7, 1). The sun overhead: the map's x is the world's -y, its
  // y the world's x; its 10 m side spans clip -1 to 1.
  const Eigen::Vector3d forward(std::cos(0.26), 0, -std::sin(0.26));
  const ShadowPlacement s = place_shadow_map({3.2, 1.4, 0.6}, forward, {0, 0, 1}, 10.0);
  EXPECT_EQ(s.cell, Eigen::Vector2d(7, 1));
  EXPECT_TRUE(clip(s, {7, 1, 0}).isZero(1e-12));
  EXPECT_TRUE(clip(s, {12, 1, 0}).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(clip(s, {7, 6, 0}).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  // 20 m along the sun's ray either side of the ground.
  EXPECT_NEAR(clip(s, {7, 1, 20})(2), -1.0, 1e-12);
  EXPECT_NEAR(clip(s, {7, 1, -20})(2), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.bias, 0.02 / 40);
}

TEST(ShadowPlacement, KeptWithinACellAndAlongTheSunsRays) {
  const Eigen::Vector3d sun = Eigen::Vector3d(1, 0, 1).normalized();  // 45 deg towards +x
  // Ahead points 6.7 .. 7.49 round to 7; at 7.5 the map moves on.
  for (double x : {3.2, 3.5, 3.99}) {
    EXPECT_EQ(place_shadow_map({x, 1.4, 0.6}, Eigen::Vector3d::UnitX(), sun, 10.0).cell, Eigen::Vector2d(7, 1)) << x;
  }
  EXPECT_EQ(place_shadow_map({4.0, 1.4, 0.6}, Eigen::Vector3d::UnitX(), sun, 10.0).cell, Eigen::Vector2d(8, 1));
  // Looking straight down: ahead is +x.
  EXPECT_EQ(place_shadow_map({3.2, 1.4, 0.6}, -Eigen::Vector3d::UnitZ(), sun, 10.0).cell, Eigen::Vector2d(7, 1));
  // A caster and its shadow on the ground fall on one texel: same clip x, y.
  const ShadowPlacement s = place_shadow_map({3.2, 1.4, 0.6}, Eigen::Vector3d::UnitX(), sun, 10.0);
  const Eigen::Vector3d ground(8, 2, 0), top = ground + 0.5 * sun;
  EXPECT_TRUE(clip(s, ground).head<2>().isApprox(clip(s, top).head<2>(), 1e-12));
  EXPECT_LT(clip(s, top)(2), clip(s, ground)(2));  // the caster is nearer the sun
}

}  // namespace
}  // namespace lavender::render
