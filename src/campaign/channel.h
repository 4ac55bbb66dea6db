// Messages between the batch's parent and its workers, over one stream
// socket per worker: a type byte, a 4-byte length, then that many bytes.
// Writes block until the whole message is out (the reader drains promptly);
// a peer that is gone is an error, never a SIGPIPE.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lavender::campaign::channel {

enum class Type : std::uint8_t {
  // worker -> parent
  kReady = 1,          // segmenters built; waiting for orders
  kPrepareFailed = 2,  // payload: why (the segmenters could not be built)
  kProgress = 3,       // payload: simulated seconds so far, a double
  kFinished = 4,       // payload: result.json, '\0', trajectory.csv
  kFailed = 5,         // payload: why the run could not be carried out
  // parent -> worker
  kRun = 6,            // payload: the item's index, a uint64
};

struct Message {
  Type type;
  std::string payload;
};

// Sends one message; false when the peer has gone (errno tells why).
bool send(int fd, Type type, std::string_view payload = {});

// Reads one whole message, waiting for it; nullopt at end of stream or on an error.
std::optional<Message> receive(int fd);

// The parent's side: bytes as they come, split into whole messages.
class Reader {
 public:
  // Reads what `fd` has now (call when poll says it is readable). Returns
  // false at end of stream or on an error; messages read before stay in next().
  bool read_from(int fd);
  // The oldest whole message not yet taken.
  std::optional<Message> next();

 private:
  std::string buffer_;
};

std::string pack_u64(std::uint64_t v);
std::string pack_double(double v);
std::uint64_t unpack_u64(std::string_view bytes);  // 0 unless 8 bytes
double unpack_double(std::string_view bytes);      // 0 unless 8 bytes

}  // namespace lavender::campaign::channel
