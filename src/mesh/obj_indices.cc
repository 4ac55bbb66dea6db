#include "obj_indices.h"

#include <array>
#include <cstdlib>
#include <sstream>

#include "lavender/common/error.h"

namespace lavender::mesh {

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
    if (keyword == "v") ++declared[kVertex];
    if (keyword == "vt") ++declared[kTexture];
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
