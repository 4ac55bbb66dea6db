// The one place that checks input files and output folders: every message
// names the path and the reason.
#include "lavender/io/files.h"

#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "lavender/common/error.h"

namespace lavender::io {
namespace {

namespace fs = std::filesystem;

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lavender_files_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of the InputError `f` throws, or "" if it throws none.
  template <class F>
  static std::string error_of(F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(Files, InputFileMissingFolderEmptyOrReadable) {
  EXPECT_EQ(error_of([&] { check_input_file(dir_ / "absent.yaml", "world file"); }), path("absent.yaml") + ": no such file");
  EXPECT_EQ(error_of([&] { check_input_file(dir_, "world file"); }), dir_.string() + ": is a folder, not a world file");
  std::ofstream(dir_ / "empty.yaml").close();
  EXPECT_EQ(error_of([&] { check_input_file(dir_ / "empty.yaml"); }), path("empty.yaml") + ": the file is empty");
  std::ofstream(dir_ / "full.yaml") << "a: 1\n";
  EXPECT_EQ(error_of([&] { check_input_file(dir_ / "full.yaml"); }), "");
  // A file where a folder should be on the way.
  EXPECT_EQ(error_of([&] { check_input_file(dir_ / "full.yaml" / "x.yaml"); }), path("full.yaml/x.yaml") + ": no such file");
}

TEST_F(Files, UnreadableFileGivesTheSystemsReason) {
  std::ofstream(dir_ / "secret.yaml") << "a: 1\n";
  fs::permissions(dir_ / "secret.yaml", fs::perms::none);
  // root reads anything: the rule can only be seen as another user.
  if (::geteuid() == 0) GTEST_SKIP() << "running as root, who can read a file without permissions";
  EXPECT_EQ(error_of([&] { read_file(dir_ / "secret.yaml"); }), path("secret.yaml") + ": cannot read (Permission denied)");
}

TEST_F(Files, ReadFileChecksThenReads) {
  std::ofstream(dir_ / "a.txt") << "hello";
  EXPECT_EQ(read_file(dir_ / "a.txt"), "hello");
  EXPECT_EQ(error_of([&] { read_file(dir_, "table.csv"); }), dir_.string() + ": is a folder, not a table.csv");
  // A pipe passes the check; what it gives must not be empty.
  EXPECT_EQ(error_of([&] { read_file("/dev/null"); }), "/dev/null: the file is empty");
}

TEST_F(Files, InputFolderMissingFileEmptyOrReadable) {
  EXPECT_EQ(error_of([&] { check_input_folder(dir_ / "absent", "dataset folder"); }), path("absent") + ": no such folder");
  std::ofstream(dir_ / "f.txt") << "x";
  EXPECT_EQ(error_of([&] { check_input_folder(dir_ / "f.txt", "dataset folder"); }),
            path("f.txt") + ": is a file, not a dataset folder");
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(error_of([&] { check_input_folder(dir_ / "empty"); }), path("empty") + ": the folder is empty");
  EXPECT_EQ(error_of([&] { check_input_folder(dir_); }), "");
}

TEST_F(Files, OutputFolderIsCreatedOrRefusedWithTheReason) {
  create_output_folder(dir_ / "a" / "b", "--out " + path("a/b"));
  EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
  create_output_folder(dir_ / "a" / "b", "--out " + path("a/b"));  // already there: fine
  EXPECT_EQ(error_of([] { create_output_folder("/proc/x", "--out /proc/x"); }),
            "--out /proc/x: cannot create the folder (No such file or directory)");
  std::ofstream(dir_ / "file") << "x";
  EXPECT_EQ(error_of([&] { create_output_folder(dir_ / "file", "--out F"); }), "--out F: is a file, not a folder");
  EXPECT_EQ(error_of([&] { create_output_folder(dir_ / "file" / "sub", "--out S"); }),
            "--out S: cannot create the folder (Not a directory)");
}

TEST_F(Files, WriteFailuresNameTheFileAndTheReason) {
  write_file_atomic(dir_ / "new" / "a.txt", "x");
  EXPECT_EQ(read_file(dir_ / "new" / "a.txt"), "x");
  std::ofstream(dir_ / "file") << "x";
  EXPECT_EQ(error_of([&] { write_file_atomic(dir_ / "file" / "a.txt", "x"); }),
            path("file/a.txt") + ": cannot create its folder (Not a directory)");
  fs::create_directories(dir_ / "taken");
  std::ofstream(dir_ / "taken" / "inside") << "x";
  EXPECT_EQ(error_of([&] { write_file_atomic(dir_ / "taken", "x"); }),
            path("taken") + ": cannot be replaced (Is a directory)");
  EXPECT_FALSE(fs::exists(path("taken") + ".tmp." + std::to_string(::getpid())));  // the temporary is gone
}

}  // namespace
}  // namespace lavender::io
