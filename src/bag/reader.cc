#include "lavender/bag/reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "ros_io.h"

namespace lavender::bag {
namespace {

namespace fs = std::filesystem;

enum class Kind { kRgb, kDepth, kMask };

struct Encoding {
  const char* name;
  int cv_type;
  int bytes;
};
constexpr Encoding kEncodings[] = {{"rgb8", CV_8UC3, 3},    {"bgr8", CV_8UC3, 3},   {"16UC1", CV_16UC1, 2},
                                   {"mono16", CV_16UC1, 2}, {"32FC1", CV_32FC1, 4}, {"mono8", CV_8UC1, 1},
                                   {"8UC1", CV_8UC1, 1}};

const char* expected_encodings(Kind kind) {
  switch (kind) {
    case Kind::kRgb: return "rgb8 or bgr8";
    case Kind::kDepth: return "16UC1 (mm) or 32FC1 (m)";
    case Kind::kMask: return "mono8";
  }
  return "";
}

std::optional<Encoding> encoding_for(Kind kind, const std::string& e) {
  const auto it = std::find_if(std::begin(kEncodings), std::end(kEncodings), [&](const Encoding& x) { return e == x.name; });
  if (it == std::end(kEncodings)) return std::nullopt;
  const bool fits = kind == Kind::kRgb ? it->cv_type == CV_8UC3
                    : kind == Kind::kDepth ? it->cv_type == CV_16UC1 || it->cv_type == CV_32FC1
                                           : it->cv_type == CV_8UC1;
  return fits ? std::optional(*it) : std::nullopt;
}

// One image topic's messages, checked, in stamp order.
struct Stream {
  std::string topic;
  struct Message {
    double stamp_s;
    int width, height;
    std::size_t index;  // in the reader's order
    int cv_type;
    bool bgr;
  };
  std::vector<Message> messages;
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out.append(out.empty() ? "" : ", ").append(n);
  return out.empty() ? "none" : out;
}

// Index of the message of `s` nearest to `t` within `tolerance`.
std::optional<std::size_t> nearest(const Stream& s, double t, double tolerance) {
  const auto it = std::lower_bound(s.messages.begin(), s.messages.end(), t,
                                   [](const Stream::Message& m, double x) { return m.stamp_s < x; });
  std::optional<std::size_t> best;
  double best_dt = tolerance;
  for (auto c = it == s.messages.begin() ? it : it - 1; c != s.messages.end() && c <= it; ++c) {
    const double dt = std::abs(c->stamp_s - t);
    if (dt <= best_dt) best = static_cast<std::size_t>(c - s.messages.begin()), best_dt = dt;
  }
  return best;
}

double half_period(const Stream& s) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < s.messages.size(); ++i) dt.push_back(s.messages[i].stamp_s - s.messages[i - 1].stamp_s);
  if (dt.empty()) return 0;
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2] / 2;
}

}  // namespace

struct BagFrames::Impl {
  fs::path file;
  std::unique_ptr<ros_io::Reader> bag;
  std::optional<Stream> rgb, depth, mask;
  struct Frame {
    double stamp_s;
    std::optional<std::size_t> rgb, mask;
    std::size_t depth;
  };
  std::vector<Frame> frames;
  std::size_t unpaired = 0;

  [[noreturn]] void fail(const std::string& what) const {
    std::string m = file.string();
    m.append(": ").append(what);
    throw InputError(m);
  }

  // The stream of `topic` when the bag has it as images; none when it does
  // not and it is not `required`.
  std::optional<Stream> stream(const std::string& topic, Kind kind, bool required) {
    const auto type = bag->type_of(topic);
    if (!type) {
      if (required) fail("topic " + topic + ": not in the bag (it has " + joined(bag->topics()) + ")");
      return std::nullopt;
    }
    if (*type != "sensor_msgs/Image") fail("topic " + topic + ": is " + *type + ", expected sensor_msgs/Image");
    Stream s{topic, {}};
    std::vector<ros_io::ImageHeader> headers;
    try {
      headers = bag->images(topic);
    } catch (const ros_io::Refused& e) {
      fail("topic " + topic + ": " + e.what());
    }
    for (std::size_t i = 0; i < headers.size(); ++i) {
      const ros_io::ImageHeader& h = headers[i];
      const auto enc = encoding_for(kind, h.encoding);
      if (!enc) fail("topic " + topic + ": encoding '" + h.encoding + "', expected " + expected_encodings(kind));
      if (h.bigendian && enc->bytes > 1) fail("topic " + topic + ": big-endian images are not read");
      const std::size_t row = std::size_t(h.width) * enc->bytes;
      if (h.width <= 0 || h.height <= 0 || h.step < row || h.data_size < h.step * h.height) {
        fail("topic " + topic + ": an image whose data is shorter than its " + std::to_string(h.width) + "x" +
             std::to_string(h.height) + " pixels (truncated message)");
      }
      s.messages.push_back({h.stamp_s, h.width, h.height, i, enc->cv_type, h.encoding == "bgr8"});
    }
    std::stable_sort(s.messages.begin(), s.messages.end(),
                     [](const auto& a, const auto& b) { return a.stamp_s < b.stamp_s; });
    if (s.messages.empty()) {
      if (required) fail("topic " + topic + ": no messages");
      return std::nullopt;
    }
    return s;
  }

  cv::Mat pixels(const Stream& s, std::size_t i) const {
    const Stream::Message& m = s.messages[i];
    try {
      cv::Mat img = bag->pixels(s.topic, m.index, m.cv_type);
      if (m.bgr) cv::cvtColor(img, img, cv::COLOR_BGR2RGB);
      return img;
    } catch (const ros_io::Refused& e) {
      fail("topic " + s.topic + ": " + e.what());
    }
  }
};

BagFrames::BagFrames(const fs::path& path, const Topics& topics, const FrameNeeds& needs)
    : impl_(std::make_unique<Impl>()) {
  Impl& b = *impl_;
  b.file = path;
  io::check_input_file(path, "bag");
  try {
    b.bag = std::make_unique<ros_io::Reader>(path.string());
  } catch (const ros_io::Unindexed& e) {
    b.fail(std::string("not a complete bag: ") + e.what());
  } catch (const ros_io::Refused& e) {
    b.fail(e.what());
  }
  b.rgb = b.stream(topics.rgb, Kind::kRgb, needs.rgb);
  b.depth = b.stream(topics.depth, Kind::kDepth, true);
  b.mask = b.stream(topics.mask, Kind::kMask, needs.mask);

  const Stream& ref = b.rgb ? *b.rgb : *b.depth;
  const double tol = half_period(ref);
  for (std::size_t i = 0; i < ref.messages.size(); ++i) {
    const double t = ref.messages[i].stamp_s;
    Impl::Frame f{t, b.rgb ? std::optional(i) : std::nullopt, std::nullopt, 0};
    const auto d = b.rgb ? nearest(*b.depth, t, tol) : std::optional(i);
    if (b.mask) f.mask = nearest(*b.mask, t, tol);
    if (!d || (needs.mask && !f.mask)) {
      ++b.unpaired;
      continue;
    }
    f.depth = *d;
    if (f.rgb) {
      const auto& c = b.rgb->messages[*f.rgb];
      const auto& z = b.depth->messages[f.depth];
      if (c.width != z.width || c.height != z.height) {
        b.fail("topic " + topics.depth + ": " + std::to_string(z.width) + "x" + std::to_string(z.height) +
               ", but topic " + topics.rgb + " is " + std::to_string(c.width) + "x" + std::to_string(c.height) +
               " (expected depth aligned to colour)");
      }
    }
    b.frames.push_back(f);
  }
  if (b.frames.empty()) {
    std::string partners = topics.depth;
    if (needs.mask) partners.append(" and ").append(topics.mask);
    char why[400];
    std::snprintf(why, sizeof why, "no frames: none of the %zu messages on %s has a partner within %.4f s on %s",
                  ref.messages.size(), ref.topic.c_str(), tol, partners.c_str());
    b.fail(why);
  }
}

BagFrames::~BagFrames() = default;
std::size_t BagFrames::size() const { return impl_->frames.size(); }
std::size_t BagFrames::unpaired() const { return impl_->unpaired; }
bool BagFrames::has_rgb() const { return impl_->rgb.has_value(); }
bool BagFrames::has_mask() const { return impl_->mask.has_value(); }
double BagFrames::stamp_s(std::size_t i) const { return impl_->frames.at(i).stamp_s; }

perception::Frame BagFrames::load(std::size_t i) const {
  const Impl& b = *impl_;
  const Impl::Frame& f = b.frames.at(i);
  perception::Frame out;
  if (f.rgb) out.rgb = b.pixels(*b.rgb, *f.rgb);
  const cv::Mat depth = b.pixels(*b.depth, f.depth);
  if (depth.type() == CV_32FC1) {
    out.depth_m = depth;
    cv::patchNaNs(out.depth_m, 0.0);
  } else {
    out.depth_m = io::depth_m_from_mm(depth);
  }
  if (f.mask) {
    const cv::Mat m = b.pixels(*b.mask, *f.mask) != 0;
    out.mask = m / 255;
  }
  return out;
}

std::size_t export_frames(const BagFrames& frames, const fs::path& out_dir) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const perception::Frame f = frames.load(i);
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06zu", i);
    const std::string s = stem;
    if (!f.rgb.empty()) io::write_rgb(out_dir / (s + "_rgb.png"), f.rgb);
    io::write_depth_mm_png(out_dir / (s + "_depth.png"), f.depth_m);
    if (!f.mask.empty()) {
      cv::Mat mask = f.mask * 255;
      if (mask.size() != f.depth_m.size()) cv::resize(mask, mask, f.depth_m.size(), 0, 0, cv::INTER_NEAREST);
      io::write_gray(out_dir / (s + "_mask.png"), mask);
    }
  }
  return frames.size();
}

}  // namespace lavender::bag
