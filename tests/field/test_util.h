// Helpers shared by the field tests.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lavender/common/error.h"

namespace lavender::field::test {

inline const std::filesystem::path kRepo = LAVENDER_SOURCE_DIR;
inline const std::filesystem::path kAssets = kRepo / "assets";

inline std::vector<std::filesystem::path> world_files() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(kRepo / "worlds")) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("lavender_field_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The message of the InputError `f` throws, or "" if it throws none.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace lavender::field::test
