#include "lavender/io/output_folder.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <optional>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "lavender/common/error.h"
#include "lavender/io/files.h"

namespace lavender::io {
namespace fs = std::filesystem;

namespace {

std::string system_reason(int error) { return std::error_code(error, std::generic_category()).message(); }

// The process that holds the folder's lock, or nullopt when nobody does
// (no lock file, or a stale one). Takes nothing.
std::optional<std::string> lock_holder(const fs::path& dir) {
  const fs::path file = dir / kLockFileName;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::optional<std::string> holder;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
    char pid[32] = {};
    const ssize_t n = ::read(fd, pid, sizeof pid - 1);
    std::string text = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "";
    text.erase(std::remove(text.begin(), text.end(), '\n'), text.end());
    holder = text.empty() ? "unknown" : text;
  }
  ::close(fd);
  return holder;
}

[[noreturn]] void refuse_in_use(const OutputRule& rule, const std::string& holder) {
  throw InputError(rule.label + ": in use by another lavender command (process " + holder +
                   "): wait for it to finish, or choose another folder");
}

// The longest name the system allows in the folder's nearest existing
// ancestor (255 on Linux file systems), and the longest path.
void check_path_lengths(const fs::path& dir, const OutputRule& rule) {
  fs::path existing = fs::absolute(dir);
  std::error_code ec;
  while (!existing.empty() && !fs::exists(existing, ec)) existing = existing.parent_path();
  long name_max = ::pathconf(existing.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = NAME_MAX;
  const fs::path absolute_dir = fs::absolute(dir).lexically_normal();
  for (const fs::path& relative : rule.longest_paths) {
    const fs::path full = absolute_dir / relative;
    for (const fs::path& part : full) {
      if (static_cast<long>(part.native().size()) > name_max) {
        throw InputError(rule.label + ": the name " + part.string() + " (" + std::to_string(part.native().size()) +
                         " characters) is longer than the system allows (" + std::to_string(name_max) + ")");
      }
    }
    if (full.native().size() >= PATH_MAX) {
      throw InputError(rule.label + ": the folder's path is too long: " + full.string() + " would be " +
                       std::to_string(full.native().size()) + " characters, the system allows " +
                       std::to_string(PATH_MAX - 1));
    }
  }
}

// The folder's entries less those that hold one of the command's inputs.
std::vector<fs::path> own_entries(const fs::path& dir, const OutputRule& rule) {
  std::vector<fs::path> out;
  for (const fs::path& entry : folder_entries(dir)) {
    const fs::path e = fs::weakly_canonical(entry);
    bool holds_input = false;
    for (const fs::path& input : rule.inputs_inside) {
      const fs::path i = fs::weakly_canonical(input);
      const auto [end, _] = std::mismatch(e.begin(), e.end(), i.begin(), i.end());
      holds_input |= end == e.end();
    }
    if (!holds_input) out.push_back(entry);
  }
  return out;
}

std::string listed(const std::vector<fs::path>& entries) {
  std::string out;
  for (std::size_t i = 0; i < entries.size() && i < 3; ++i) out += (i ? ", " : "") + entries[i].filename().string();
  if (entries.size() > 3) out += ", ...";
  return out + " (" + std::to_string(entries.size()) + (entries.size() == 1 ? " entry)" : " entries)");
}

}  // namespace

std::vector<fs::path> folder_entries(const fs::path& dir) {
  std::vector<fs::path> entries;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() != kLockFileName) entries.push_back(it->path());
  }
  if (ec) throw InputError(dir.string() + ": cannot read the folder (" + ec.message() + ")");
  std::sort(entries.begin(), entries.end());
  return entries;
}

void check_output_folder(const fs::path& dir, const OutputRule& rule) {
  check_path_lengths(dir, rule);
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (st.type() == fs::file_type::not_found) return;
  if (ec) throw InputError(rule.label + ": cannot read (" + ec.message() + ")");
  if (!fs::is_directory(st)) throw InputError(rule.label + ": is a file, not a folder");
  if (const auto holder = lock_holder(dir)) refuse_in_use(rule, *holder);
  const std::vector<fs::path> entries = own_entries(dir, rule);
  if (entries.empty() || rule.existing != Existing::kRefuse) return;
  throw InputError(rule.label + ": the folder already holds " + listed(entries) + ": give " + kReplaceFlag +
                   " to replace them" + (rule.can_resume ? ", or --resume to go on with them" : "") +
                   ", or choose another folder");
}

void claim_output_files(const std::vector<fs::path>& files, const OutputRule& rule) {
  std::vector<fs::path> existing;
  std::error_code ec;
  for (const fs::path& f : files) {
    if (fs::exists(f, ec)) existing.push_back(f);
  }
  if (existing.empty() || rule.existing == Existing::kResume) return;
  if (rule.existing == Existing::kRefuse) {
    std::string names;
    for (const fs::path& f : existing) names += (names.empty() ? "" : ", ") + f.string();
    throw InputError(rule.label + ": " + names + (existing.size() == 1 ? " exists" : " exist") + " already: give " +
                     kReplaceFlag + " to replace " + (existing.size() == 1 ? "it" : "them") +
                     (rule.can_resume ? ", or --resume to go on with them" : "") + ", or choose another name");
  }
  for (const fs::path& f : existing) {
    fs::remove(f, ec);
    if (ec) throw InputError(rule.label + ": cannot remove " + f.string() + " (" + ec.message() + ")");
  }
}

OutputFolder::OutputFolder(fs::path dir, OutputRule rule) : dir_(std::move(dir)) {
  check_output_folder(dir_, rule);
  create_output_folder(dir_, rule.label);
  const fs::path file = dir_ / kLockFileName;
  lock_fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw InputError(rule.label + ": cannot make its lock file (" + system_reason(errno) + ")");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (error == EWOULDBLOCK) refuse_in_use(rule, lock_holder(dir_).value_or("unknown"));
    throw InputError(rule.label + ": cannot lock the folder (" + system_reason(error) + ")");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::write(lock_fd_, pid.data(), pid.size()) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the number: only the message would lack it.
  }
  if (rule.existing == Existing::kReplace) {
    for (const fs::path& entry : own_entries(dir_, rule)) {
      std::error_code ec;
      fs::remove_all(entry, ec);
      if (ec) throw InputError(rule.label + ": cannot remove " + entry.string() + " (" + ec.message() + ")");
    }
  }
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ < 0) return;
  // Removed while still held, so that no other command takes a file that is about to go.
  std::error_code ignored;
  fs::remove(dir_ / kLockFileName, ignored);
  ::close(lock_fd_);
}

}  // namespace lavender::io
