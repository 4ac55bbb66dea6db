// Where relative paths named in configuration are found.
#include "lavender/config/search_path.h"

#include <cstdlib>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lavender/common/error.h"

namespace lavender::config {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class SearchPath : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("lavender_search_path_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    for (const char* d : {"scenario", "first", "second"}) fs::create_directories(root_ / d / "worlds");
    ::unsetenv("LAVENDER_PATH");
  }
  void TearDown() override {
    ::unsetenv("LAVENDER_PATH");
    fs::remove_all(root_);
  }
  fs::path touch(const std::string& relative) {
    const fs::path p = root_ / relative;
    std::ofstream(p) << "x\n";
    return p;
  }
  void set_path(const std::string& entries) { ::setenv("LAVENDER_PATH", entries.c_str(), 1); }

  fs::path root_;
};

TEST_F(SearchPath, TheReferringFilesFolderComesFirst) {
  const fs::path beside = touch("scenario/worlds/w.yaml");
  touch("first/worlds/w.yaml");
  set_path((root_ / "first").string());
  EXPECT_EQ(look_up("worlds/w.yaml", root_ / "scenario").found, beside);
}

TEST_F(SearchPath, LavenderPathEntriesAreSearchedInOrderAndMissingOnesSkipped) {
  touch("first/worlds/w.yaml");
  const fs::path second = touch("second/worlds/only_second.yaml");
  set_path((root_ / "nowhere").string() + "::" + (root_ / "first").string() + ":" + (root_ / "second").string());
  EXPECT_EQ(look_up("worlds/w.yaml", root_ / "scenario").found, root_ / "first/worlds/w.yaml");
  EXPECT_EQ(look_up("worlds/only_second.yaml", root_ / "scenario").found, second);
  const std::vector<fs::path> folders = data_folders();
  ASSERT_GE(folders.size(), 2u);
  EXPECT_EQ(folders[0], root_ / "first");
  EXPECT_EQ(folders[1], root_ / "second");
}

TEST_F(SearchPath, ATestInTheBuildFolderSeesTheSourceTreeLast) {
  // This test runs from the build folder, so the tree it was built from is a
  // data folder, after LAVENDER_PATH.
  set_path((root_ / "first").string());
  const std::vector<fs::path> folders = data_folders();
  ASSERT_EQ(folders.size(), 2u);
  EXPECT_EQ(folders[1], fs::path(LAVENDER_SOURCE_DIR));
  EXPECT_EQ(look_up("worlds/smoke.yaml", root_ / "scenario").found, fs::path(LAVENDER_SOURCE_DIR) / "worlds/smoke.yaml");
}

TEST_F(SearchPath, AnAbsolutePathIsTheOnlyCandidate) {
  const fs::path file = touch("second/worlds/w.yaml");
  const Lookup l = look_up(file.string(), root_ / "scenario");
  EXPECT_EQ(l.found, file);
  EXPECT_EQ(l.searched, std::vector<fs::path>{file});
}

TEST_F(SearchPath, AMissingFileNamesEveryPlaceSearched) {
  set_path((root_ / "first").string());
  try {
    find_path("worlds/nope.yaml", root_ / "scenario", "s.yaml: world.file", "world file");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("s.yaml: world.file: no such world file, got worlds/nope.yaml (searched: "));
    EXPECT_THAT(m, HasSubstr((root_ / "scenario/worlds/nope.yaml").string() + ", "));
    EXPECT_THAT(m, HasSubstr((root_ / "first/worlds/nope.yaml").string()));
    EXPECT_THAT(m, HasSubstr(std::string(LAVENDER_SOURCE_DIR) + "/worlds/nope.yaml)"));
  }
  EXPECT_THROW(find_path("", ".", "k", "file"), InputError);
}

TEST_F(SearchPath, FolderOfABareNameIsTheWorkingFolder) {
  EXPECT_EQ(folder_of("s.yaml"), fs::path("."));
  EXPECT_EQ(folder_of("a/b/s.yaml"), fs::path("a/b"));
}

}  // namespace
}  // namespace lavender::config
