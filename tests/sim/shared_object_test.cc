// Every library is position-independent: a shared object linked against the
// loop loads with dlopen (as Python loads an extension) and opens a run
// through the open-run API that gives the bytes `lavender run` writes.
#include <dlfcn.h>

#include <gtest/gtest.h>

#include "cli.h"

namespace lavender::sim {
namespace {

const std::string kRoot = LAVENDER_SOURCE_DIR;

TEST(SharedObject, OpensARunThroughTheLoopAndGivesLavenderRunsBytes) {
  void* so = ::dlopen(LAVENDER_SHARED_OBJECT, RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(so, nullptr) << ::dlerror();
  using DriveFn = int (*)(const char*, const char*);
  const auto drive = reinterpret_cast<DriveFn>(::dlsym(so, "lavender_drive_first_run"));
  ASSERT_NE(drive, nullptr) << ::dlerror();

  testing::ScratchDir dir("shared_object");
  const std::string scenario = kRoot + "/scenarios/smoke.yaml";
  const std::filesystem::path csv = dir / "from_shared_object.csv";
  EXPECT_EQ(drive(scenario.c_str(), csv.c_str()), 0) << testing::read_text(csv);
  const auto cli = testing::run_lavender("run " + scenario + " --out " + (dir / "cli").string());
  ASSERT_EQ(cli.status, 0) << cli.err;
  const std::string expected = testing::read_text(dir / "cli/run_00_seed_1/trajectory.csv");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(testing::read_text(csv), expected);
  ::dlclose(so);
}

}  // namespace
}  // namespace lavender::sim
