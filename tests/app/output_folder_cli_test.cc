// One rule for every command that writes a folder (io/output_folder.h): a
// folder that holds something is refused, exit 2, saying how to go on; with
// --replace nothing of its old content stays; a folder in use by another
// command is refused naming its process; a path too long for the system is
// refused before any work.
#include <sys/file.h>
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::run_lavender;
using testing::ScratchDir;

const std::string kSource = LAVENDER_SOURCE_DIR;
const std::string kSmoke = kSource + "/scenarios/smoke.yaml";
const std::string kWorld = kSource + "/worlds/smoke.yaml";

// Short runs: the smoke row cut to 2 m.
const std::string kShort = " --set world.rows.length_m=2 --set monitors.time_limit_s=6";

void expect_refused(const testing::CommandResult& r, const std::string& label) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(label + ": the folder already holds"));
  EXPECT_THAT(r.err, HasSubstr("--replace"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("internal error")));
}

TEST(OutputFolderCli, EveryCommandRefusesAFolderThatHoldsAFile) {
  ScratchDir dir("output_refused");
  fs::create_directories(dir / "full");
  std::ofstream(dir / "full" / "notes.txt") << "mine\n";
  const std::string full = (dir / "full").string();
  expect_refused(run_lavender("run " + kSmoke + kShort + " --out " + full), "--out " + full);
  expect_refused(run_lavender("field " + kWorld + " --out " + full), "--out " + full);
  expect_refused(run_lavender("render " + kWorld + " --pose 0.5,0.7,0 --out " + full), "--out " + full);
  expect_refused(run_lavender("dataset --worlds " + kWorld + " --frames 1 --out " + full), "--out " + full);
  // The file is still there, alone.
  EXPECT_EQ(testing::read_text(dir / "full" / "notes.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "full"), fs::directory_iterator()), 1);
}

TEST(OutputFolderCli, ReplaceKeepsNothingOfTheOldContent) {
  ScratchDir dir("output_replace");
  const std::string out = (dir / "r2").string();
  ASSERT_EQ(run_lavender("run " + kSmoke + kShort + " --set runs.count=2 --out " + out).status, 0);
  ASSERT_TRUE(fs::exists(dir / "r2" / "run_01_seed_2"));
  const auto again = run_lavender("run " + kSmoke + kShort + " --set runs.count=1 --out " + out);
  expect_refused(again, "--out " + out);
  const auto replaced = run_lavender("run " + kSmoke + kShort + " --set runs.count=1 --out " + out + " --replace");
  ASSERT_EQ(replaced.status, 0) << replaced.err;
  EXPECT_FALSE(fs::exists(dir / "r2" / "run_01_seed_2"));
  EXPECT_TRUE(fs::exists(dir / "r2" / "run_00_seed_1" / "result.json"));
  EXPECT_FALSE(fs::exists(dir / "r2" / ".lavender.lock")) << "the lock goes with the command";

  // A dataset over a larger one keeps none of its frames.
  const std::string ds = (dir / "ds").string();
  ASSERT_EQ(run_lavender("dataset --worlds " + kWorld + " --frames 3 --out " + ds).status, 0);
  ASSERT_EQ(run_lavender("dataset --worlds " + kWorld + " --frames 1 --out " + ds + " --replace").status, 0);
  EXPECT_TRUE(fs::exists(dir / "ds" / "000000_rgb.png"));
  EXPECT_FALSE(fs::exists(dir / "ds" / "000001_rgb.png"));
  EXPECT_FALSE(fs::exists(dir / "ds" / "000002_mask.png"));
}

TEST(OutputFolderCli, AFolderInUseIsRefusedNamingTheProcess) {
  ScratchDir dir("output_locked");
  fs::create_directories(dir / "busy");
  // Another command's lock, held by this test process.
  const int fd = ::open((dir / "busy" / ".lavender.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(::write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  const std::string busy = (dir / "busy").string();
  const auto r = run_lavender("run " + kSmoke + kShort + " --out " + busy + " --replace");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("in use by another lavender command (process " + pid + ")"));
  EXPECT_FALSE(fs::exists(dir / "busy" / "run_00_seed_1"));
  ::close(fd);
  // Released: a lock file nobody holds is stale, and the folder is taken.
  const auto after = run_lavender("run " + kSmoke + kShort + " --out " + busy);
  EXPECT_EQ(after.status, 0) << after.err;
}

TEST(OutputFolderCli, APathTooLongIsRefusedBeforeAnyRun) {
  ScratchDir dir("output_long");
  // 4060-4110 characters: a folder the system can make, whose run files
  // (".../run_00_seed_1/trajectory.tum.tmp.N", 41 more) it cannot.
  std::string out = dir.path().string();
  while (out.size() < 4060) out += "/" + std::string(50, 'd');
  const auto r = run_lavender("run " + kSmoke + kShort + " --out " + out);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("the folder's path is too long"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("set-up")));
  const auto name = run_lavender("run " + kSmoke + kShort + " --out " + (dir / std::string(300, 'n')).string());
  EXPECT_EQ(name.status, 2) << name.err;
  EXPECT_THAT(name.err, HasSubstr("longer than the system allows"));
}

TEST(OutputFolderCli, TrainRefusesAModelThatExists) {
  ScratchDir dir("output_train");
  std::ofstream(dir / "model.pt") << "an earlier model\n";
  ASSERT_EQ(run_lavender("dataset --worlds " + kWorld + " --frames 2 --out " + (dir / "ds").string()).status, 0);
  const auto r = run_lavender("train --data " + (dir / "ds").string() + " --out " + (dir / "model.pt").string() +
                              " --epochs 1 --arch small");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("exists already: give --replace"));
  EXPECT_EQ(testing::read_text(dir / "model.pt"), "an earlier model\n");
}

}  // namespace
}  // namespace lavender
