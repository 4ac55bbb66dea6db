// The ROS side of the bag module: rosbag and the message types, behind
// plain types. ROS 1's generated messages use std::allocator<void>::rebind,
// which C++20 removed, so ros_io.cc alone is compiled as C++17 and this
// header must stay C++17 (no lavender headers, which are C++20).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace lavender::bag::ros_io {

// What rosbag or a message's decoding refused; the reader adds the file.
struct Refused : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct Unindexed : Refused {
  using Refused::Refused;
};

struct Transform {
  std::string parent, child;
  Eigen::Isometry3d parent_from_child;
};

struct CameraInfo {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // ROS's convention: pixel centres at whole numbers
  std::string frame_id;
};

// Times are simulated seconds. rosbag refuses to store a message at time 0:
// such a message is stored at the least time it takes (1 ns), its header
// stamp stays 0.
class Writer {
 public:
  explicit Writer(const std::string& path);  // LZ4 chunks
  ~Writer();
  void image(const std::string& topic, double t_s, const cv::Mat& img, const std::string& encoding,
             const std::string& frame_id);
  void camera_info(const std::string& topic, double t_s, const CameraInfo& info);
  void twist(const std::string& topic, double t_s, double v_mps, double omega_radps);
  void odometry(const std::string& topic, double t_s, const Transform& frame_from_base, const Eigen::Vector3d& v_in_base,
                const Eigen::Vector3d& w_in_base);
  void tf(const std::string& topic, double t_s, const std::vector<Transform>& transforms);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ImageHeader {
  double stamp_s = 0;
  std::string encoding;
  int width = 0, height = 0;
  bool bigendian = false;
  std::size_t step = 0, data_size = 0;
};

class Reader {
 public:
  explicit Reader(const std::string& path);  // throws Unindexed, Refused
  ~Reader();
  std::vector<std::string> topics() const;
  std::optional<std::string> type_of(const std::string& topic) const;
  // The headers of a topic's images in bag order; remembers where each is.
  std::vector<ImageHeader> images(const std::string& topic);
  // Image i of `topic` (as images() listed them), its rows as they are.
  cv::Mat pixels(const std::string& topic, std::size_t i, int cv_type) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lavender::bag::ros_io
