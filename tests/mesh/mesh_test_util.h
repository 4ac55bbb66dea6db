// What the mesh tests share: a fresh temporary folder, an InputError's message.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "lavender/common/error.h"

namespace lavender::mesh::test {

inline std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("lavender_mesh_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_text(const std::filesystem::path& file, std::string_view text) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

// The InputError's message `f` throws; "" when it throws none.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace lavender::mesh::test
