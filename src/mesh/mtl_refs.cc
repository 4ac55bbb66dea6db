#include "mtl_refs.h"

#include <algorithm>
#include <array>

#include "lavender/common/error.h"

namespace lavender::mesh {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim_start(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  return s;
}

std::string_view trim_end(std::string_view s) {
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits off the first word of `rest` (after blanks); `rest` keeps what follows it.
std::string_view next_word(std::string_view& rest) {
  rest = trim_start(rest);
  const std::size_t end = std::min(rest.find_first_of(" \t"), rest.size());
  const std::string_view word = rest.substr(0, end);
  rest.remove_prefix(end);
  return word;
}

// Calls `line(number, keyword, rest)` for each line of `text`.
template <class F>
void for_each_line(std::string_view text, F&& line) {
  int number = 0;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    std::string_view rest = text.substr(0, end);
    text.remove_prefix(std::min(end + 1, text.size()));
    ++number;
    const std::string_view keyword = next_word(rest);
    line(number, keyword, rest);
  }
}

// How many words after a texture option assimp 5.2 skips.
int option_arguments(std::string_view option) {
  if (option == "-o" || option == "-s" || option == "-t") return 3;
  if (option == "-mm") return 2;
  static constexpr std::array<std::string_view, 8> kOneArgument = {"-clamp", "-type",  "-blendu", "-blendv",
                                                                   "-boost", "-texres", "-bm",    "-imfchan"};
  return std::find(kOneArgument.begin(), kOneArgument.end(), option) != kOneArgument.end() ? 1 : 0;
}

bool is_image_statement(std::string_view keyword) {
  return keyword.starts_with("map_") || keyword == "bump" || keyword == "norm" || keyword == "disp" ||
         keyword == "refl";
}

}  // namespace

std::vector<std::string> read_obj_material_libraries(std::string_view obj) {
  std::vector<std::string> libraries;
  for_each_line(obj, [&](int, std::string_view keyword, std::string_view rest) {
    // assimp keeps trailing blanks in the name (and then finds no file).
    rest = trim_start(rest);
    if (!rest.empty() && rest.back() == '\r') rest.remove_suffix(1);
    if (keyword == "mtllib" && !rest.empty()) libraries.emplace_back(rest);
  });
  return libraries;
}

MtlRefs read_mtl_refs(std::string_view mtl, const std::string& name) {
  MtlRefs refs;
  for_each_line(mtl, [&](int number, std::string_view keyword, std::string_view rest) {
    if (keyword == "newmtl") refs.materials.push_back({std::string(trim_end(trim_start(rest))), false});
    if (keyword == "Kd" && !refs.materials.empty()) refs.materials.back().has_diffuse_colour = true;
    if (!is_image_statement(keyword)) return;
    for (rest = trim_start(rest); rest.starts_with('-'); rest = trim_start(rest)) {
      const std::string_view option = next_word(rest);
      for (int k = option_arguments(option); k > 0; --k) next_word(rest);
    }
    const std::string_view file = trim_end(trim_start(rest));
    if (file.empty()) {
      throw InputError(name + ": MTL line " + std::to_string(number) + ": " + std::string(keyword) +
                       " names no file (after its options: -o, -s and -t take three numbers)");
    }
    refs.images.push_back({std::string(keyword), std::string(file), number});
  });
  return refs;
}

}  // namespace lavender::mesh
