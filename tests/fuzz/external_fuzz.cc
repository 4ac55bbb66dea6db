// A message from an external process (docs/external.md), as the program
// reads it: header, fields and the accessors the drivers use. The child's
// bytes are untrusted: a malformed message may only be refused with
// wire::ProtocolError, and an accepted one must describe only bytes it holds.
#include "fuzz_input.h"
#include "lavender/external/wire.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender::external::wire;
  try {
    const Message m = parse(lavender::fuzz::bytes(data, size));
    for (const Field& f : m.fields) {
      if (const auto* a = std::get_if<Array>(&f.value)) {
        std::size_t count = 1;
        for (std::uint32_t d : a->dims) count *= d;
        if (a->offset + a->bytes > m.payload.size() || count * dtype_size(a->dtype) != a->bytes) {
          lavender::fuzz::finding("array field " + f.name + " describes bytes the message does not hold");
        }
      }
      try {
        (void)m.number(f.name);
        (void)m.text(f.name);
      } catch (const ProtocolError&) {
        // a field of another kind: refused as it should be
      }
    }
  } catch (const ProtocolError&) {
    // the expected refusal of a malformed message
  } catch (const std::exception& e) {
    lavender::fuzz::escaped(e);
  }
  return 0;
}
