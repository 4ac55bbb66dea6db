// The HTML pages of `lavender regress --html FILE` and `lavender compare
// --html FILE` (docs/evaluation.md#html-pages): one self-contained file each
// (html/page.h), with what changed highlighted: regressed checks and runs
// that now fail in red, improvements in green, differing settings and new
// runs in yellow.
#pragma once

#include <filesystem>

#include "lavender/evaluation/compare.h"
#include "lavender/evaluation/regress.h"

namespace lavender::evaluation {

// The report's checks as a page, written atomically to `file`.
void write_regress_page(const RegressReport& report, const std::filesystem::path& baseline,
                        const std::filesystem::path& current, const std::filesystem::path& file);

// The comparison as a page: the groups, the thresholds, every pair of runs
// and compare_picture(), written atomically to `file`.
void write_compare_page(const CompareReport& report, const std::filesystem::path& file);

}  // namespace lavender::evaluation
