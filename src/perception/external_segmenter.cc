#include "lavender/perception/external_segmenter.h"

#include <cstring>
#include <stdexcept>
#include <utility>

namespace lavender::perception {

namespace wire = external::wire;

namespace {

std::vector<std::uint32_t> dims_of(const cv::Mat& m) { return wire::image_dims(m.rows, m.cols, m.channels()); }

std::string dims_text(const std::vector<std::uint32_t>& dims) {
  std::string out = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) out += (i ? ", " : "") + std::to_string(dims[i]);
  return out + ")";
}

}  // namespace

ExternalSegmenter::ExternalSegmenter(ExternalSegmenterParams params, int perception_width, int perception_height)
    : params_(std::move(params)), perception_width_(perception_width), perception_height_(perception_height) {}

void ExternalSegmenter::start(const cv::Size& frame_size) {
  peer_ = std::make_unique<external::Peer>(external::child_spec(params_, "the external segmenter"));
  size_ = frame_size;
  frames_ = 0;
  std::string inputs;
  for (const std::string& i : params_.inputs) inputs += (inputs.empty() ? "" : ",") + i;
  wire::Outgoing hello(wire::Type::kHello, 0);
  hello.add("protocol", std::int64_t{wire::kVersion})
      .add("role", "segmenter")
      .add("run_id", "")
      .add("seed", std::int64_t{0})
      .add("inputs", inputs)
      .add("width", std::int64_t{frame_size.width})
      .add("height", std::int64_t{frame_size.height})
      .add("perception_width", std::int64_t{perception_width_})
      .add("perception_height", std::int64_t{perception_height_});
  peer_->greet(hello, params_.start_timeout_s);
}

cv::Mat ExternalSegmenter::segment(const Frame& frame) {
  const auto need = [&](const cv::Mat& m, const char* what) -> const cv::Mat& {
    if (m.empty()) throw std::invalid_argument(std::string("external segmenter: the frame has no ") + what);
    if (!m.isContinuous()) throw std::logic_error(std::string("external segmenter: the ") + what + " is not continuous");
    return m;
  };
  const cv::Mat& first = params_.receives("rgb") ? need(frame.rgb, "colour") : params_.receives("depth") ? need(frame.depth_m, "depth") : need(frame.label, "labels");
  // A frame of another size than the hello announced: a fresh hello.
  if (!peer_ || !peer_->alive() || first.size() != size_) start(first.size());
  const std::uint32_t n = frames_;
  wire::Outgoing out(wire::Type::kFrame, n);
  if (params_.receives("rgb")) out.add_array("rgb", wire::DType::kU8, dims_of(frame.rgb), need(frame.rgb, "colour").data);
  if (params_.receives("depth")) out.add_array("depth", wire::DType::kF32, dims_of(frame.depth_m), need(frame.depth_m, "depth").data);
  if (params_.receives("labels")) out.add_array("labels", wire::DType::kU8, dims_of(frame.label), need(frame.label, "labels").data);
  const wire::Message reply = peer_->exchange(out, wire::Type::kMask, params_.timeout_s);
  ++frames_;

  const wire::Field* field = reply.find("mask");
  const auto* a = field ? std::get_if<wire::Array>(&field->value) : nullptr;
  const std::vector<std::uint32_t> want{static_cast<std::uint32_t>(size_.height), static_cast<std::uint32_t>(size_.width)};
  if (!a) peer_->fail("mask " + std::to_string(n) + ": must have an array field mask");
  if (a->dtype != wire::DType::kU8 || a->dims != want) {
    peer_->fail("mask " + std::to_string(n) + ": must be B (uint8) " + dims_text(want) + ", the frame's size, got " +
                static_cast<char>(a->dtype) + " " + dims_text(a->dims));
  }
  cv::Mat mask(size_.height, size_.width, CV_8U);
  std::memcpy(mask.data, reply.data(*a), a->bytes);
  double lo = 0, hi = 0;
  cv::minMaxLoc(mask, &lo, &hi);
  if (hi > 1) peer_->fail("mask " + std::to_string(n) + ": values must be 0 or 1, got " + std::to_string(static_cast<int>(hi)));
  return mask;
}

}  // namespace lavender::perception
