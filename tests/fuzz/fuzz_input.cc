#include "fuzz_input.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <typeinfo>

#include <unistd.h>

namespace lavender::fuzz {
namespace fs = std::filesystem;

namespace {

// Removes the folder when the process ends normally (libFuzzer's -runs and
// -max_total_time end with exit()).
struct OwnFolder {
  fs::path path;
  OwnFolder() {
    path = fs::temp_directory_path() / ("lavender-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~OwnFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

}  // namespace

const fs::path& fresh_folder() {
  static OwnFolder folder;
  for (const auto& entry : fs::directory_iterator(folder.path)) fs::remove_all(entry.path());
  return folder.path;
}

fs::path write_input(const fs::path& folder, const std::string& name, std::string_view content) {
  const fs::path file = folder / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (!out.flush()) finding(file.string() + ": cannot be written");
  return file;
}

void finding(const std::string& what) {
  std::fprintf(stderr, "FINDING: %s\n", what.c_str());
  std::abort();
}

void escaped(const std::exception& e) {
  finding(std::string("an exception other than InputError escaped: ") + typeid(e).name() + ": " + e.what());
}

}  // namespace lavender::fuzz
