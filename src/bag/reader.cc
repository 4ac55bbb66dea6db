#include "lavender/bag/reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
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

// The planar pose of an odometry message: the yaw as the recorder stored it
// (ros_io::exact_rotation), else the quaternion's yaw.
geometry::Pose2 planar(const ros_io::Transform& t) {
  const Eigen::Quaterniond& q = t.rotation;
  const double yaw = ros_io::axis_angle(q, 2).value_or(
      std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z())));
  return {t.translation.x(), t.translation.y(), yaw};
}

// The pose at `t`: the message of that stamp, else interpolated between the
// two around it; none outside the messages' span.
std::optional<geometry::Pose2> pose_at(const std::vector<ros_io::StampedPose>& odom, double t) {
  const auto it = std::lower_bound(odom.begin(), odom.end(), t,
                                   [](const ros_io::StampedPose& p, double x) { return p.stamp_s < x; });
  if (it != odom.end() && it->stamp_s == t) return planar(it->frame_from_child);
  if (it == odom.begin() || it == odom.end()) return std::nullopt;
  const geometry::Pose2 a = planar(std::prev(it)->frame_from_child), b = planar(it->frame_from_child);
  const double f = (t - std::prev(it)->stamp_s) / (it->stamp_s - std::prev(it)->stamp_s);
  return geometry::Pose2{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
                         geometry::wrap_angle(a.yaw + f * geometry::wrap_angle(b.yaw - a.yaw))};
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
    std::optional<geometry::Pose2> odometry;
  };
  std::vector<Frame> frames;
  std::size_t unpaired = 0, unmasked = 0;
  std::optional<Calibration> calibration;

  // A topic that is not there is none; one of another type is refused.
  bool has(const std::string& topic, const char* type) const {
    const auto t = bag->type_of(topic);
    if (t && *t != type) fail("topic " + topic + ": is " + *t + ", expected " + type);
    return t.has_value();
  }

  // Runs `read` on the bag, naming `topic` in what it refuses.
  template <class F>
  auto reading(const std::string& topic, F&& read) const {
    try {
      return read();
    } catch (const ros_io::Refused& e) {
      fail("topic " + topic + ": " + e.what());
    }
  }

  // camera_info's pinhole, and base_link -> its frame through /tf_static
  // (each child's parent, up to base_link) as the body-like camera frame.
  void read_calibration(const Topics& topics, const Stream& images) {
    if (!has(topics.camera_info, "sensor_msgs/CameraInfo")) return;
    const auto info = reading(topics.camera_info, [&] { return bag->first_camera_info(topics.camera_info); });
    if (!info) return;
    const Stream::Message& img = images.messages.front();
    if (info->width != img.width || info->height != img.height) {
      fail("topic " + topics.camera_info + ": " + std::to_string(info->width) + "x" + std::to_string(info->height) +
           ", but topic " + images.topic + " is " + std::to_string(img.width) + "x" + std::to_string(img.height));
    }
    Calibration c{info->width, info->height, info->fx, info->fy, info->cx + 0.5, info->cy + 0.5, std::nullopt};
    if (has(topics.tf_static, "tf2_msgs/TFMessage")) {
      std::map<std::string, ros_io::Transform> parent_of;
      for (auto& t : reading(topics.tf_static, [&] { return bag->transforms(topics.tf_static); })) {
        parent_of.emplace(t.child, t);
      }
      Eigen::Isometry3d x_from_optical = Eigen::Isometry3d::Identity();
      std::string at = info->frame_id;
      for (std::size_t hops = 0; at != frame::kBase && hops < parent_of.size(); ++hops) {
        const auto it = parent_of.find(at);
        if (it == parent_of.end()) break;
        x_from_optical = ros_io::isometry(it->second) * x_from_optical;
        at = it->second.parent;
      }
      if (at == frame::kBase) c.base_from_camera = x_from_optical * ros_io::camera_from_optical().inverse();
    }
    calibration = c;
  }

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
    Impl::Frame f{t, b.rgb ? std::optional(i) : std::nullopt, std::nullopt, 0, std::nullopt};
    const auto d = b.rgb ? nearest(*b.depth, t, tol) : std::optional(i);
    if (!d) {
      ++b.unpaired;
      continue;
    }
    if (b.mask) f.mask = nearest(*b.mask, t, tol);
    if (b.mask && !f.mask) ++b.unmasked;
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
  const auto none_paired = [&](const std::string& partner) {
    char why[400];
    std::snprintf(why, sizeof why, "no frames: none of the %zu messages on %s has a partner within %.4f s on %s",
                  ref.messages.size(), ref.topic.c_str(), tol, partner.c_str());
    b.fail(why);
  };
  if (b.frames.empty()) none_paired(topics.depth);
  if (needs.mask && b.unmasked == b.frames.size()) none_paired(topics.mask);

  if (b.has(topics.odom, "nav_msgs/Odometry")) {
    auto odom = b.reading(topics.odom, [&] { return b.bag->odometry(topics.odom); });
    std::stable_sort(odom.begin(), odom.end(), [](const auto& x, const auto& y) { return x.stamp_s < y.stamp_s; });
    for (Impl::Frame& f : b.frames) f.odometry = pose_at(odom, f.stamp_s);
  }
  b.read_calibration(topics, *b.depth);
}

BagFrames::~BagFrames() = default;
std::size_t BagFrames::size() const { return impl_->frames.size(); }
std::size_t BagFrames::unpaired() const { return impl_->unpaired; }
bool BagFrames::has_rgb() const { return impl_->rgb.has_value(); }
bool BagFrames::has_mask() const { return impl_->mask.has_value(); }
double BagFrames::stamp_s(std::size_t i) const { return impl_->frames.at(i).stamp_s; }
bool BagFrames::masked(std::size_t i) const { return impl_->frames.at(i).mask.has_value(); }
std::size_t BagFrames::unmasked() const { return impl_->unmasked; }
std::optional<geometry::Pose2> BagFrames::odometry(std::size_t i) const { return impl_->frames.at(i).odometry; }
const std::optional<Calibration>& BagFrames::calibration() const { return impl_->calibration; }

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

namespace {

// Depth as a mm PNG holds it (what replay reads back), each pixel on its own
// side of the controller's cut.
cv::Mat depth_keeping_cut(const cv::Mat& depth_m, double threshold_m) {
  cv::Mat mm = io::depth_mm_from_m(depth_m);
  const float cut = static_cast<float>(threshold_m);  // as control/histogram.cc compares
  const auto kept = [cut](float m) { return m > 0.0f && m <= cut; };
  const cv::Mat back = io::depth_m_from_mm(mm);
  for (int i = 0; i < mm.rows; ++i) {
    const float* d = depth_m.ptr<float>(i);
    const float* r = back.ptr<float>(i);
    auto* o = mm.ptr<std::uint16_t>(i);
    for (int j = 0; j < mm.cols; ++j) {
      if (o[j] == 0 || kept(r[j]) == kept(d[j])) continue;
      if (kept(d[j])) --o[j]; else ++o[j];
    }
  }
  return io::depth_m_from_mm(mm);
}

}  // namespace

void export_frames(const BagFrames& frames, const fs::path& out_dir, double depth_threshold_m) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const perception::Frame f = frames.load(i);
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06zu", i);
    const std::string s = stem;
    if (!f.rgb.empty()) io::write_rgb(out_dir / (s + "_rgb.png"), f.rgb);
    io::write_depth_mm_png(out_dir / (s + "_depth.png"), depth_keeping_cut(f.depth_m, depth_threshold_m));
    if (!f.mask.empty()) {
      cv::Mat mask = f.mask * 255;
      if (mask.size() != f.depth_m.size()) cv::resize(mask, mask, f.depth_m.size(), 0, 0, cv::INTER_NEAREST);
      io::write_gray(out_dir / (s + "_mask.png"), mask);
    }
  }
}

}  // namespace lavender::bag
