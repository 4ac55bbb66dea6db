// The shipped weights (Large and Small) load and still segment: rendered
// frames from a world they were not trained on, scored by `lavender eval-seg`.
#include <sstream>

#include <gtest/gtest.h>

#include "cli.h"

namespace lavender {
namespace {

class ShippedModel : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedModel, SegmentsHeldOutFramesWell) {
  const std::string root = LAVENDER_SOURCE_DIR;
  testing::ScratchDir dir(std::string("shipped_model_") + GetParam());
  auto r = testing::run_lavender("dataset --worlds " + root + "/worlds/curved.yaml --frames 8 --seed 77 --lighting nominal --out " +
                                 (dir / "data").string());
  ASSERT_EQ(r.status, 0) << r.err;
  r = testing::run_lavender("eval-seg --model " + root + "/assets/models/lavender_" + GetParam() + ".pt --data " +
                            (dir / "data").string());
  ASSERT_EQ(r.status, 0) << r.err;
  // The report's "overall" line: IoU, precision, recall, frames.
  std::istringstream report(r.out);
  double iou = -1;
  for (std::string line; std::getline(report, line);) {
    std::istringstream fields(line);
    std::string group;
    if (fields >> group && group == "overall") fields >> iou;
  }
  // Held-out IoU of both models is about 0.9 (assets/models/README.md); 8
  // frames vary more than 300, hence the margin.
  EXPECT_GT(iou, 0.8) << r.out;
}

INSTANTIATE_TEST_SUITE_P(LargeAndSmall, ShippedModel, ::testing::Values("large", "small"));

}  // namespace
}  // namespace lavender
