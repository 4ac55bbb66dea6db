// A recorded frame through replay's folder reader, as `lavender replay`
// reads one: the input is split into an RGB PNG and a depth PNG (a 4-byte
// little-endian length of the RGB part, the RGB part, the depth part),
// written as 000000_rgb.png and 000000_depth.png in a folder of their own,
// scanned and loaded at the perception's size. A frame that loads must be
// that size.
#include <algorithm>

#include "fuzz_input.h"
#include "lavender/perception/params.h"
#include "lavender/replay/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  if (size < 4) return 0;
  const std::size_t rgb_size = std::min<std::size_t>(
      size - 4, data[0] | data[1] << 8 | data[2] << 16 | static_cast<std::size_t>(data[3]) << 24);
  const auto input = fuzz::bytes(data + 4, size - 4);
  const auto& folder = fuzz::fresh_folder();
  fuzz::write_input(folder, "000000_rgb.png", input.substr(0, rgb_size));
  fuzz::write_input(folder, "000000_depth.png", input.substr(rgb_size));
  const perception::PerceptionParams size_used;
  fuzz::expect_only_input_errors([&] {
    const replay::RecordingNeeds needs{.rgb = true, .mask = false};
    for (const auto& frame_files : replay::scan_recording(folder, needs)) {
      const perception::Frame frame = replay::load_frame(frame_files, needs, size_used.width, size_used.height);
      for (const cv::Mat* m : {&frame.rgb, &frame.depth_m}) {
        if (m->cols != size_used.width || m->rows != size_used.height) fuzz::finding("a frame of the wrong size");
      }
    }
  });
  return 0;
}
