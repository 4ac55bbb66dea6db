#include "archive_check.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <optional>

#include <zlib.h>

#include "lavender/common/error.h"

namespace lavender::nn {
namespace {

// The CRC-32 of a record's bytes: as they are (stored) or inflated (deflated,
// torch compresses its code records); nullopt when the deflated stream is
// damaged or does not inflate to `size` bytes.
std::optional<std::uint32_t> record_crc(std::string_view data, std::uint32_t method, std::uint32_t size) {
  if (method == 0) {
    if (data.size() != size) return std::nullopt;
    return static_cast<std::uint32_t>(::crc32_z(0, reinterpret_cast<const Bytef*>(data.data()), data.size()));
  }
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return std::nullopt;  // raw deflate, as zip holds it
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  uLong crc = 0, inflated = 0;
  unsigned char out[1 << 16];
  int status = Z_OK;
  while (status == Z_OK) {
    z.next_out = out;
    z.avail_out = sizeof out;
    status = inflate(&z, Z_NO_FLUSH);
    const uInt n = static_cast<uInt>(sizeof out - z.avail_out);
    crc = ::crc32(crc, out, n);
    inflated += n;
    if (status == Z_BUF_ERROR && z.avail_in == 0) break;  // truncated
  }
  inflateEnd(&z);
  if (status != Z_STREAM_END || inflated != size) return std::nullopt;
  return static_cast<std::uint32_t>(crc);
}

class Zip {
 public:
  Zip(std::string_view bytes, const std::string& name, const std::string& written_by)
      : bytes_(bytes), name_(name), written_by_(written_by) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(name_ + ": not a readable model file (" + why + ")");
  }

  // Printable ASCII and white space in its first 512 bytes (YAML, JSON, a script).
  bool is_text() const {
    const std::size_t n = std::min<std::size_t>(bytes_.size(), 512);
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char c = static_cast<unsigned char>(bytes_[i]);
      if (!(std::isprint(c) || std::isspace(c))) return false;
    }
    return n > 0;
  }

  // Little-endian fields at `at`, inside the file.
  std::uint32_t u16(std::size_t at) const { return byte(at) | byte(at + 1) << 8; }
  std::uint32_t u32(std::size_t at) const { return u16(at) | u16(at + 2) << 16; }
  void need(std::size_t at, std::size_t n, const char* what) const {
    if (at > bytes_.size() || n > bytes_.size() - at) fail(std::string(what) + " outside the file");
  }

  void check() const {
    // A model is a zip archive (torch::save's): say what else it is, not
    // which part of a zip it lacks.
    if (bytes_.size() < 4 || u32(0) != 0x04034b50u) {
      fail("not a zip archive, as " + written_by_ + " writes" + (is_text() ? ": it is a text file" : ""));
    }
    // The end of central directory: 22 bytes and a comment of up to 65535.
    if (bytes_.size() < 22) fail("too short for a zip archive");
    std::size_t end = std::string_view::npos;
    for (std::size_t at = bytes_.size() - 22;; --at) {
      if (u32(at) == 0x06054b50u) {
        end = at;
        break;
      }
      if (at == 0 || bytes_.size() - at > 22 + 65535) break;
    }
    if (end == std::string_view::npos) fail("no zip directory");
    const std::uint32_t entries = u16(end + 10), directory_size = u32(end + 12);
    std::size_t at = u32(end + 16);
    need(at, directory_size, "the zip directory");
    for (std::uint32_t i = 0; i < entries; ++i) {
      need(at, 46, "a zip directory entry");
      if (u32(at) != 0x02014b50u) fail("a damaged zip directory");
      const std::uint32_t method = u16(at + 10), crc = u32(at + 16), packed = u32(at + 20), size = u32(at + 24);
      const std::uint32_t name_length = u16(at + 28), extra = u16(at + 30), comment = u16(at + 32);
      const std::size_t local = u32(at + 42);
      need(at + 46, name_length, "a record name");
      const std::string record(bytes_.substr(at + 46, name_length));
      if (method != 0 && method != 8) fail("record " + record + " is neither stored nor deflated");
      need(local, 30, "a record");
      if (u32(local) != 0x04034b50u) fail("record " + record + " has a damaged header");
      const std::size_t data = local + 30 + u16(local + 26) + u16(local + 28);
      need(data, packed, "a record's data");
      if (record_crc(bytes_.substr(data, packed), method, size) != crc) {
        fail("record " + record + " fails its CRC-32: the file is damaged");
      }
      at += 46 + name_length + extra + comment;
    }
  }

 private:
  std::uint32_t byte(std::size_t at) const {
    need(at, 1, "a zip field");
    return static_cast<std::uint8_t>(bytes_[at]);
  }

  std::string_view bytes_;
  const std::string& name_;
  const std::string& written_by_;
};

}  // namespace

void check_archive_integrity(std::string_view bytes, const std::string& name, const std::string& written_by) {
  Zip(bytes, name, written_by).check();
}

}  // namespace lavender::nn
