#include "obj_indices.h"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "lavender/common/error.h"

namespace lavender::mesh {
namespace {

// The coordinates of a `v` or `vt` line counted as assimp counts them: a
// word is one when it starts with a digit or a sign, or with nan or inf.
// Returns -1 when a counted word is not wholly a finite number.
int coordinate_count(std::istringstream& words) {
  int count = 0;
  for (std::string word; words >> word;) {
    if (word[0] == '#') break;
    const unsigned char c = static_cast<unsigned char>(word[0]);
    std::string lower;
    for (char ch : word.substr(0, 3)) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (!std::isdigit(c) && c != '-' && c != '+' && lower != "nan" && lower != "inf") continue;
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (*end != '\0' || !std::isfinite(x)) return -1;
    ++count;
  }
  return count;
}

}  // namespace

void check_obj_indices(std::string_view bytes, const std::string& name) {
  enum Kind { kVertex, kTexture, kNormal };
  static constexpr std::array<const char*, 3> kWhat = {"vertex", "texture coordinate", "normal"};
  std::array<long long, 3> declared{};   // so far
  std::array<long long, 3> highest{};    // the highest positive index used
  std::array<int, 3> highest_line{};
  auto fail = [&](int line, const std::string& what) -> void {
    throw InputError(name + ": OBJ line " + std::to_string(line) + ": " + what);
  };
  std::size_t at = 0;
  for (int line_number = 1; at < bytes.size(); ++line_number) {
    // A line, joined with the next ones where it ends in a backslash (as assimp reads it).
    std::string line;
    const int first_line = line_number;
    for (;;) {
      const std::size_t end = bytes.find('\n', at);
      std::string_view part = bytes.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at);
      at = end == std::string_view::npos ? bytes.size() : end + 1;
      if (!part.empty() && part.back() == '\r') part.remove_suffix(1);
      if (part.empty() || part.back() != '\\' || at >= bytes.size()) {
        line += part;
        break;
      }
      part.remove_suffix(1);
      line += part;
      line += ' ';
      ++line_number;
    }
    // assimp ends a line at a NUL byte; an OBJ file is text and has none.
    if (line.find('\0') != std::string::npos) fail(first_line, "a NUL byte (an OBJ file is text)");
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword)) continue;
    // assimp throws mid-import on another count of coordinates, leaking.
    if (keyword == "v") {
      const int n = coordinate_count(words);
      if (n != 3 && n != 4 && n != 6 && n != 7) {
        fail(first_line, "a vertex needs 3, 4, 6 or 7 finite numbers (x y z [w] [r g b]), each starting with a digit "
                         "or a sign");
      }
      ++declared[kVertex];
    }
    if (keyword == "vt") {
      const int n = coordinate_count(words);
      if (n != 2 && n != 3) {
        fail(first_line, "a texture coordinate needs 2 or 3 finite numbers, each starting with a digit or a sign");
      }
      ++declared[kTexture];
    }
    if (keyword == "vn") ++declared[kNormal];
    // assimp reads an element by the line's first character ("l1 2" is a line).
    if (keyword[0] != 'f' && keyword[0] != 'l' && keyword[0] != 'p') continue;
    int corners = 0;  // with a vertex index that reads as a number
    for (std::string corner; words >> corner;) {
      if (corner[0] == '#') break;
      std::size_t from = 0;
      for (int kind = kVertex; kind <= kNormal && from <= corner.size(); ++kind) {
        const std::size_t slash = corner.find('/', from);
        const std::string text = corner.substr(from, slash == std::string::npos ? std::string::npos : slash - from);
        from = slash == std::string::npos ? corner.size() + 1 : slash + 1;
        if (text.empty()) continue;
        char* end = nullptr;
        const long long index = std::strtoll(text.c_str(), &end, 10);
        if (end == text.c_str()) continue;  // not a number: assimp's to reject
        if (kind == kVertex) ++corners;
        if (index == 0) fail(first_line, std::string(kWhat[kind]) + " index 0 (indices start at 1)");
        if (index < 0 && index < -declared[kind]) {  // not -index: strtoll's LLONG_MIN has no negation
          fail(first_line, std::string(kWhat[kind]) + " index " + text + " before the first " + kWhat[kind]);
        }
        if (index > highest[kind]) highest[kind] = index, highest_line[kind] = first_line;
      }
    }
    // A line of one vertex: assimp leaks the mesh it was building.
    if (keyword[0] == 'l' && corners < 2) fail(first_line, "a line element needs two vertices at least");
  }
  for (int kind = kVertex; kind <= kNormal; ++kind) {
    if (highest[kind] > declared[kind]) {
      fail(highest_line[kind], std::string(kWhat[kind]) + " index " + std::to_string(highest[kind]) + " but the file has " +
                                   std::to_string(declared[kind]));
    }
  }
}

}  // namespace lavender::mesh
