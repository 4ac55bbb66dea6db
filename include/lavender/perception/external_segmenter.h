// perception.segmenter: external (docs/external.md): a process of the
// user's makes each mask, in lockstep over external::Peer's socket. Its
// process starts at the first frame (so that hello can give the frame's
// size) and is kept for later runs; after a fault, which ends the run,
// the next frame starts a fresh one.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "lavender/external/peer.h"
#include "lavender/perception/params.h"
#include "lavender/perception/segmenter.h"

namespace lavender::perception {

class ExternalSegmenter final : public Segmenter {
 public:
  // `params.command[0]` as planning found it.
  ExternalSegmenter(ExternalSegmenterParams params, int perception_width, int perception_height);

  // Sends the frame's inputs and returns the mask the process sends back,
  // checked: (H, W) uint8 of the frame's size, every value 0 or 1. Throws
  // external::Fault (the process killed) on any failure.
  cv::Mat segment(const Frame& frame) override;
  std::string name() const override { return "external"; }

 private:
  void start(const cv::Size& frame_size);

  ExternalSegmenterParams params_;
  int perception_width_, perception_height_;
  std::unique_ptr<external::Peer> peer_;
  cv::Size size_;            // the frames its hello announced
  std::uint32_t frames_ = 0; // sent since its hello
};

}  // namespace lavender::perception
