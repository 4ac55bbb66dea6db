// CSV cells as the result tables write and read them (RFC 4180 quoting:
// a cell with a comma, a quote or a line break is quoted, quotes doubled).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace lavender::io::csv {

inline std::string quote(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A number with `decimals` decimals (decimals < 0: the shortest form that
// reads back to the same double); empty for NaN, so "no value" is an empty cell.
inline std::string number(double v, int decimals = -1) {
  if (std::isnan(v)) return "";
  char text[64];
  if (decimals < 0) return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

// Splits one line into cells; false on an unterminated quote.
inline bool split(const std::string& line, std::vector<std::string>& cells) {
  cells.assign(1, "");
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  return !quoted;
}

}  // namespace lavender::io::csv
