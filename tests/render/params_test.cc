// RenderParams' rules, as the config reader applies them to a file's
// `render:` section (no GL needed).
#include "lavender/render/params.h"

#include <gtest/gtest.h>

#include "lavender/common/error.h"

namespace lavender::render {
namespace {

// The message of reading `yaml` as the render section, or "" when it reads.
std::string error_of(const std::string& yaml) {
  const config::Document doc = config::from_string("render: " + yaml + "\n", "r.yaml");
  RenderParams params;
  config::Reader reader(doc);
  try {
    reader.read_at("render", params);
    reader.finish();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderParams, DefaultsAndAscendingLevelsRead) {
  EXPECT_EQ(error_of("{}"), "");
  EXPECT_EQ(error_of("{lod_medium_m: 2, lod_coarse_m: 4, lod_far_m: 8, lod_distant_m: 16}"), "");
  // Equal starts skip a level: the far level is never drawn here.
  EXPECT_EQ(error_of("{lod_far_m: 14, lod_distant_m: 14}"), "");
}

TEST(RenderParams, LevelsOutOfOrderNameTheKeyTheValueAndTheRule) {
  EXPECT_EQ(error_of("{lod_far_m: 2}"), "r.yaml: render.lod_far_m: must be >= lod_coarse_m (3), got 2");
  EXPECT_EQ(error_of("{lod_medium_m: 5}"), "r.yaml: render.lod_coarse_m: must be >= lod_medium_m (5), got 3");
  EXPECT_EQ(error_of("{lod_distant_m: 6.5}"), "r.yaml: render.lod_distant_m: must be >= lod_far_m (7), got 6.5");
}

TEST(RenderParams, SizesMustBeSane) {
  EXPECT_EQ(error_of("{far_m: 0.05}"),
            "r.yaml: render.far_m: must be > 0.05 (the near clipping plane's farthest), got 0.05");
  EXPECT_EQ(error_of("{shadow_map_px: 32}"), "r.yaml: render.shadow_map_px: must be an integer in [64, 8192], got 32");
  EXPECT_EQ(error_of("{terrain_lod_m: 0}"), "r.yaml: render.terrain_lod_m: must be > 0, got 0");
  EXPECT_EQ(error_of("{shadow_extent_m: -1}"), "r.yaml: render.shadow_extent_m: must be > 0, got -1");
}

}  // namespace
}  // namespace lavender::render
