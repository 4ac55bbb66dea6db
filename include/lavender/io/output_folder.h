// The folder a command fills: one rule for every command that writes one.
//
// A folder that already holds something is refused (exit status 2, saying
// how to go on) unless the command is told to replace it (`--replace`: its
// old content goes, all of it) or resumes it (`lavender run --resume`). A
// folder is locked while a command fills it: a second command given the same
// folder is refused, naming the first one's process. The lock is a file in
// the folder, `.lavender.lock`, held with flock(2) (released by the system
// when the process ends, however it ends) and removed when the command is
// done; a lock file that nobody holds is stale and is taken over.
//
// The checks come in two steps so that a command refuses before any work
// (`check_output_folder`, which writes nothing) and creates, locks and empties
// the folder only once its inputs are known good (`OutputFolder`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lavender::io {

// What a command does with a folder that already holds something.
enum class Existing {
  kRefuse,   // refuse it: the default of every command
  kReplace,  // remove everything in it first (--replace)
  kResume,   // keep it: the command goes on with what is there (run --resume)
};

// The flag that replaces a folder, the same for every command.
inline constexpr const char* kReplaceFlag = "--replace";
inline constexpr const char* kLockFileName = ".lavender.lock";

struct OutputRule {
  std::string label;                 // starts messages: "--out r2", "results folder results/smoke"
  Existing existing = Existing::kRefuse;
  bool can_resume = false;           // the command has --resume (said in the refusal)
  // Paths the command will write, relative to the folder: each is checked
  // against the system's limits on name and path length before any work.
  std::vector<std::filesystem::path> longest_paths;
  // Inputs of the command that may lie inside the folder (lavender merge's
  // shard folders, DIR/shards/K): the entries that hold them are neither
  // counted as "something else" nor ever removed.
  std::vector<std::filesystem::path> inputs_inside;
};

// Writes nothing. Throws InputError when the path is a file, when the folder
// holds something and the rule is kRefuse ("<label>: the folder already holds
// a, b, ... (3 entries): give --replace to replace them, or --resume to go on
// with them"), when another process holds its lock ("<label>: in use by
// another lavender command (process 1234)"), or when a path it will write is
// too long for the system.
void check_output_folder(const std::filesystem::path& dir, const OutputRule& rule);

// Checks again, then creates the folder (and its parents), checks that files
// can be made in it, takes its lock and, with kReplace, empties it. The lock
// is held until the object is destroyed (and by the processes forked while
// it lives, which share it).
class OutputFolder {
 public:
  OutputFolder(std::filesystem::path dir, OutputRule rule);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
  int lock_fd_ = -1;
};

// The same rule for a command that writes files beside others instead of a
// folder (lavender train's MODEL, MODEL.ckpt, MODEL.json): any of them that
// exists is refused with kRefuse, removed with kReplace, kept with kResume.
void claim_output_files(const std::vector<std::filesystem::path>& files, const OutputRule& rule);

// The entries of an output folder other than its lock file, sorted by name.
std::vector<std::filesystem::path> folder_entries(const std::filesystem::path& dir);

}  // namespace lavender::io
