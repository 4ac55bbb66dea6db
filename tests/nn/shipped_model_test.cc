// The shipped weights (Large and Small) load and still segment: rendered
// frames from a world they were not trained on, scored by `lavender eval-seg`.
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

// Every string anywhere in `j`.
void strings_in(const nlohmann::json& j, std::vector<std::string>& out) {
  if (j.is_string()) out.push_back(j.get<std::string>());
  if (j.is_structured()) {
    for (const auto& item : j) strings_in(item, out);
  }
}

// The card names its data by the command and seed that made it, never by a
// path of the machine that trained the model.
TEST_P(ShippedModel, CardNamesTheDataByCommandAndSeedNotByPath) {
  const std::string card_file = std::string(LAVENDER_SOURCE_DIR) + "/assets/models/lavender_" + GetParam() + ".json";
  const nlohmann::json card = nlohmann::json::parse(testing::read_text(card_file));
  EXPECT_FALSE(card.contains("data"));
  const std::string command = card.at("dataset").at("command");
  const std::uint64_t seed = card.at("dataset").at("seed");
  EXPECT_EQ(command.rfind("lavender dataset --worlds ", 0), 0u) << command;
  EXPECT_NE(command.find(" --seed " + std::to_string(seed) + " "), std::string::npos) << command;
  std::vector<std::string> strings;
  strings_in(card, strings);
  for (const auto& s : strings) {
    EXPECT_FALSE(!s.empty() && s.front() == '/') << s;
    EXPECT_EQ(s.find(" /"), std::string::npos) << s;
  }
}

INSTANTIATE_TEST_SUITE_P(LargeAndSmall, ShippedModel, ::testing::Values("large", "small"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

}  // namespace
}  // namespace lavender
