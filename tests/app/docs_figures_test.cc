// Figures that the docs quote from committed results are the results' own:
// each quoted line or number is compared with the file it describes, so a
// baseline that moves on purpose fails here until the docs move with it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = LAVENDER_SOURCE_DIR;

std::string rounded(double x, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, x);
  return text;
}

// The table rows ("| test ..." and "| overall ...") of a Markdown text.
std::vector<std::string> table_rows(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| test ", 0) == 0 || line.rfind("| overall ", 0) == 0) rows.push_back(line);
  }
  return rows;
}

TEST(DocsFigures, MetricsExampleTableIsPaperSimsBaseline) {
  const std::string docs = testing::read_text(kSource / "docs" / "metrics.md");
  const std::size_t at = docs.find("### paper_sim");
  ASSERT_NE(at, std::string::npos);
  const std::string example = docs.substr(at, docs.find("```", at) - at);
  EXPECT_EQ(table_rows(example), table_rows(testing::read_text(kSource / "results" / "baseline" / "paper_sim" / "table.md")));
}

TEST(DocsFigures, BaselineReadmeQuotesTheBaselinesRmse) {
  const std::string readme = testing::read_text(kSource / "results" / "baseline" / "README.md");
  const auto coverage = nlohmann::json::parse(testing::read_text(kSource / "results" / "baseline" / "coverage_smoke" / "summary.json"));
  EXPECT_THAT(readme, ::testing::HasSubstr("pooled RMSE " + rounded(coverage.at("rmse_mean_m"), 3) + " m"));
  const auto paper = nlohmann::json::parse(testing::read_text(kSource / "results" / "baseline" / "paper_sim" / "summary.json"));
  const std::string overall = rounded(paper.at("rmse_mean_m"), 3) + " ± " + rounded(paper.at("rmse_std_m"), 3);
  EXPECT_THAT(readme, ::testing::HasSubstr("RMSE " + overall + " m"));
  // The project's README quotes it too, as the nn row of paper_sim.
  EXPECT_THAT(testing::read_text(kSource / "README.md"),
              ::testing::HasSubstr("| nn (the default: shipped Small model) | 3/3 | " + overall + " |"));
}

}  // namespace
}  // namespace lavender
