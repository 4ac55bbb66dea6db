#include "lavender/render/lighting.h"

#include <cmath>

#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/config/document.h"

namespace lavender::render {
namespace {

TEST(Lighting, SunDirectionFromElevationAndAzimuth) {
  LightingParams p;
  p.sun_elevation_deg = 0;
  p.sun_azimuth_deg = 90;
  EXPECT_TRUE(p.at(0).sun_direction.isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  p.sun_elevation_deg = 90;
  EXPECT_NEAR(p.at(0).sun_direction.z(), 1.0, 1e-12);
}

TEST(Lighting, ScheduleInterpolatesAndHoldsAtTheEnds) {
  LightingParams p;
  p.sun_strength = 1.0;
  LightingKeyframe cloudy, sunny;
  cloudy.time_s = 10;
  cloudy.cloud_cover = 1.0;  // strength left out: the base 1.0
  sunny.time_s = 20;
  sunny.cloud_cover = 0.0;
  sunny.sun_strength = 2.0;
  p.schedule = {cloudy, sunny};
  EXPECT_DOUBLE_EQ(p.at(0).cloud_cover, 1.0);
  EXPECT_DOUBLE_EQ(p.at(15).cloud_cover, 0.5);
  EXPECT_DOUBLE_EQ(p.at(15).sun_strength, 1.5);
  EXPECT_DOUBLE_EQ(p.at(25).cloud_cover, 0.0);
  EXPECT_DOUBLE_EQ(p.at(25).sun_strength, 2.0);
}

TEST(Lighting, AzimuthTurnsTheShortWay) {
  LightingParams p;
  p.sun_elevation_deg = 0;
  LightingKeyframe a, b;
  a.time_s = 0;
  a.sun_azimuth_deg = 350;
  b.time_s = 1;
  b.sun_azimuth_deg = 10;
  p.schedule = {a, b};
  EXPECT_TRUE(p.at(0.5).sun_direction.isApprox(Eigen::Vector3d(1, 0, 0), 1e-9));
}

TEST(Lighting, ConfigReadsTheScheduleAndChecksItsOrder) {
  const char* text =
      "lighting:\n"
      "  cloud_cover: 0.9\n"
      "  schedule:\n"
      "    - {time_s: 0, cloud_cover: 0.9}\n"
      "    - {time_s: 30, cloud_cover: 0.0, sun_strength: 1.4}\n";
  LightingParams p;
  const config::Document doc = config::from_string(text, "light.yaml");
  config::Reader reader(doc);
  reader.read_at("lighting", p);
  reader.finish();
  ASSERT_EQ(p.schedule.size(), 2u);
  EXPECT_NEAR(p.at(15).cloud_cover, 0.45, 1e-12);

  const char* unordered =
      "lighting:\n"
      "  schedule:\n"
      "    - {time_s: 5}\n"
      "    - {time_s: 5}\n";
  LightingParams q;
  const config::Document bad_doc = config::from_string(unordered, "light.yaml");
  config::Reader bad(bad_doc);
  try {
    bad.read_at("lighting", q);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("light.yaml: lighting.schedule[1].time_s: must be >"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lavender::render
