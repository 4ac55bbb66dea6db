#include "channel.h"

#include <cerrno>
#include <cstring>

#include <sys/socket.h>
#include <unistd.h>

namespace lavender::campaign::channel {
namespace {

constexpr std::size_t kHeader = 5;

bool send_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::read(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

std::uint32_t length_of(const char* header) {
  std::uint32_t length = 0;
  std::memcpy(&length, header + 1, sizeof length);
  return length;
}

}  // namespace

bool send(int fd, Type type, std::string_view payload) {
  char header[kHeader];
  header[0] = static_cast<char>(type);
  const auto length = static_cast<std::uint32_t>(payload.size());
  std::memcpy(header + 1, &length, sizeof length);
  return send_all(fd, header, kHeader) && send_all(fd, payload.data(), payload.size());
}

std::optional<Message> receive(int fd) {
  char header[kHeader];
  if (!read_all(fd, header, kHeader)) return std::nullopt;
  Message m{static_cast<Type>(header[0]), std::string(length_of(header), '\0')};
  if (!read_all(fd, m.payload.data(), m.payload.size())) return std::nullopt;
  return m;
}

bool Reader::read_from(int fd) {
  char chunk[1 << 16];
  const ssize_t n = ::read(fd, chunk, sizeof chunk);
  if (n < 0 && (errno == EINTR || errno == EAGAIN)) return true;
  if (n <= 0) return false;
  buffer_.append(chunk, static_cast<std::size_t>(n));
  return true;
}

std::optional<Message> Reader::next() {
  if (buffer_.size() < kHeader) return std::nullopt;
  const std::size_t length = length_of(buffer_.data());
  if (buffer_.size() < kHeader + length) return std::nullopt;
  Message m{static_cast<Type>(buffer_[0]), buffer_.substr(kHeader, length)};
  buffer_.erase(0, kHeader + length);
  return m;
}

std::string pack_u64(std::uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); }
std::string pack_double(double v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); }

std::uint64_t unpack_u64(std::string_view bytes) {
  std::uint64_t v = 0;
  if (bytes.size() == sizeof v) std::memcpy(&v, bytes.data(), sizeof v);
  return v;
}

double unpack_double(std::string_view bytes) {
  double v = 0;
  if (bytes.size() == sizeof v) std::memcpy(&v, bytes.data(), sizeof v);
  return v;
}

}  // namespace lavender::campaign::channel
