// Text helpers of the evaluation reports (private to src/evaluation).
#pragma once

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace lavender::evaluation::text {

// "0.0421"; "-" for no value.
inline std::string fixed(const std::optional<double>& v, int decimals = 4) {
  if (!v) return "-";
  char s[48];
  std::snprintf(s, sizeof s, "%.*f", decimals, *v);
  return s;
}

// "+0.0037"; "" unless both sides have a value.
inline std::string delta(const std::optional<double>& b, const std::optional<double>& c, int decimals = 4,
                         double scale = 1, const char* unit = "") {
  if (!b || !c) return "";
  char s[48];
  std::snprintf(s, sizeof s, "%+.*f%s", decimals, (*c - *b) * scale, unit);
  return s;
}

// Rows of cells in columns as wide as their widest cell, two spaces apart;
// the columns flagged in `right` right-aligned, the last cell never padded.
inline std::string columns(const std::vector<std::vector<std::string>>& rows, const std::vector<bool>& right) {
  std::vector<std::size_t> w;
  for (const auto& r : rows) {
    if (w.size() < r.size()) w.resize(r.size(), 0);
    for (std::size_t k = 0; k < r.size(); ++k) w[k] = std::max(w[k], r[k].size());
  }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const bool last = k + 1 == r.size();
      const std::string fill(w[k] - r[k].size(), ' ');
      const bool r_align = k < right.size() && right[k];
      line += (k ? "  " : "") + (r_align ? fill + r[k] : r[k] + (last ? "" : fill));
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace lavender::evaluation::text
