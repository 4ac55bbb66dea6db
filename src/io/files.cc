#include "lavender/io/files.h"

#include <cerrno>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <openssl/evp.h>
#include <unistd.h>

#include "lavender/common/error.h"

namespace lavender::io {
namespace fs = std::filesystem;

namespace {

std::string system_reason(int error) { return std::error_code(error, std::generic_category()).message(); }

[[noreturn]] void refuse(const fs::path& path, const std::string& why) { throw InputError(path.string() + ": " + why); }

// The path's type, or an InputError for a path that cannot even be looked at
// (a folder on the way without permission, a loop of links).
fs::file_status status_of(const fs::path& path, const char* missing) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) refuse(path, missing);
  if (ec) refuse(path, "cannot read (" + ec.message() + ")");
  return st;
}

}  // namespace

void check_input_file(const fs::path& file, std::string_view what) {
  const fs::file_status st = status_of(file, "no such file");
  if (fs::is_directory(st)) refuse(file, "is a folder, not a " + std::string(what));
  if (!fs::is_regular_file(st)) {
    // A pipe (`<(command)`) or a device: read_file sees whether it gives anything.
    if (::access(file.c_str(), R_OK) != 0) refuse(file, "cannot read (" + system_reason(errno) + ")");
    return;
  }
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) refuse(file, "cannot read (" + system_reason(errno) + ")");
  ::close(fd);
  std::error_code ec;
  if (fs::file_size(file, ec) == 0 && !ec) refuse(file, "the file is empty");
}

std::string read_file(const fs::path& file, std::string_view what) {
  check_input_file(file, what);
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse(file, "cannot read (" + system_reason(errno) + ")");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) refuse(file, "cannot read (" + system_reason(errno) + ")");
  std::string content = text.str();
  if (content.empty()) refuse(file, "the file is empty");
  return content;
}

void check_input_folder(const fs::path& dir, std::string_view what) {
  const fs::file_status st = status_of(dir, "no such folder");
  if (!fs::is_directory(st)) refuse(dir, "is a file, not a " + std::string(what));
  std::error_code ec;
  const fs::directory_iterator first(dir, ec);
  if (ec) refuse(dir, "cannot read (" + ec.message() + ")");
  if (first == fs::directory_iterator()) refuse(dir, "the folder is empty");
}

void create_output_folder(const fs::path& dir, const std::string& label) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError(label + ": is a file, not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(label + ": cannot create the folder (" + ec.message() + ")");
  // W_OK and X_OK: files can be created in it (a read-only file system says EROFS).
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(label + ": cannot write in the folder (" + system_reason(errno) + ")");
  }
}

namespace {

// Feeds a SHA-256 from `read` (which appends chunks through `update`) and
// returns the digest as hex.
template <class Read>
std::string sha256_hex(Read read) {
  const std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error("SHA-256: cannot start");
  read([&](const char* data, std::size_t size) { EVP_DigestUpdate(ctx.get(), data, size); });
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_DigestFinal_ex(ctx.get(), digest, &size);
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) hex += {kHex[digest[i] >> 4], kHex[digest[i] & 15]};
  return hex;
}

}  // namespace

std::string sha256_of_file(const fs::path& file) {
  check_input_file(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse(file, "cannot read (" + system_reason(errno) + ")");
  std::string hex = sha256_hex([&](const auto& update) {
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) update(buffer, static_cast<std::size_t>(in.gcount()));
  });
  if (in.bad()) refuse(file, "cannot read (" + system_reason(errno) + ")");
  return hex;
}

std::string sha256_of_text(std::string_view text) {
  return sha256_hex([&](const auto& update) { update(text.data(), text.size()); });
}

void write_file_atomic(const fs::path& file, std::string_view content) {
  if (file.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) refuse(file, "cannot create its folder (" + ec.message() + ")");
  }
  // A name unique to this process, so parallel writers never share a temporary.
  const fs::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) refuse(file, "cannot be written (" + system_reason(errno) + ")");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      const int error = errno;
      std::error_code ignored;
      fs::remove(tmp, ignored);
      refuse(file, "write failed (" + system_reason(error) + ")");
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    refuse(file, "cannot be replaced (" + ec.message() + ")");
  }
}

}  // namespace lavender::io
