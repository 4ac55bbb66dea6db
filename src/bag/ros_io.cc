#include "ros_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

namespace lavender::bag::ros_io {
namespace {

// Exact nanoseconds of the tick's time.
ros::Time stamp(double t_s) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(std::max<long long>(std::llround(t_s * 1e9), 0)));
  return t;
}

ros::Time bag_time(double t_s) { return std::max(stamp(t_s), ros::TIME_MIN); }

geometry_msgs::Transform transform_msg(const Eigen::Isometry3d& a_from_b) {
  geometry_msgs::Transform m;
  const Eigen::Vector3d p = a_from_b.translation();
  const Eigen::Quaterniond q(a_from_b.rotation());
  m.translation.x = p.x();
  m.translation.y = p.y();
  m.translation.z = p.z();
  m.rotation.x = q.x();
  m.rotation.y = q.y();
  m.rotation.z = q.z();
  m.rotation.w = q.w();
  return m;
}

geometry_msgs::Vector3 vector_msg(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

}  // namespace

struct Writer::Impl {
  rosbag::Bag bag;
};

Writer::Writer(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->bag.open(path, rosbag::bagmode::Write);
  impl_->bag.setCompression(rosbag::compression::LZ4);
}

Writer::~Writer() = default;

void Writer::image(const std::string& topic, double t_s, const cv::Mat& img, const std::string& encoding,
                   const std::string& frame_id) {
  sensor_msgs::Image m;
  m.header.stamp = stamp(t_s);
  m.header.frame_id = frame_id;
  m.height = static_cast<std::uint32_t>(img.rows);
  m.width = static_cast<std::uint32_t>(img.cols);
  m.encoding = encoding;
  m.is_bigendian = 0;
  const std::size_t row = static_cast<std::size_t>(img.cols) * img.elemSize();
  m.step = static_cast<std::uint32_t>(row);
  m.data.resize(row * static_cast<std::size_t>(img.rows));
  for (int r = 0; r < img.rows; ++r) std::copy_n(img.ptr<std::uint8_t>(r), row, m.data.data() + row * r);
  impl_->bag.write(topic, bag_time(t_s), m);
}

void Writer::camera_info(const std::string& topic, double t_s, const CameraInfo& k) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = stamp(t_s);
  m.header.frame_id = k.frame_id;
  m.width = static_cast<std::uint32_t>(k.width);
  m.height = static_cast<std::uint32_t>(k.height);
  m.distortion_model = "plumb_bob";
  m.D = {0, 0, 0, 0, 0};
  m.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  m.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  impl_->bag.write(topic, bag_time(t_s), m);
}

void Writer::twist(const std::string& topic, double t_s, double v_mps, double omega_radps) {
  geometry_msgs::Twist m;
  m.linear.x = v_mps;
  m.angular.z = omega_radps;
  impl_->bag.write(topic, bag_time(t_s), m);
}

void Writer::odometry(const std::string& topic, double t_s, const Transform& frame_from_base,
                      const Eigen::Vector3d& v_in_base, const Eigen::Vector3d& w_in_base) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp(t_s);
  m.header.frame_id = frame_from_base.parent;
  m.child_frame_id = frame_from_base.child;
  const geometry_msgs::Transform tf = transform_msg(frame_from_base.parent_from_child);
  m.pose.pose.position.x = tf.translation.x;
  m.pose.pose.position.y = tf.translation.y;
  m.pose.pose.position.z = tf.translation.z;
  m.pose.pose.orientation = tf.rotation;
  m.twist.twist.linear = vector_msg(v_in_base);
  m.twist.twist.angular = vector_msg(w_in_base);
  impl_->bag.write(topic, bag_time(t_s), m);
}

void Writer::tf(const std::string& topic, double t_s, const std::vector<Transform>& transforms) {
  tf2_msgs::TFMessage m;
  for (const Transform& t : transforms) {
    geometry_msgs::TransformStamped s;
    s.header.stamp = stamp(t_s);
    s.header.frame_id = t.parent;
    s.child_frame_id = t.child;
    s.transform = transform_msg(t.parent_from_child);
    m.transforms.push_back(s);
  }
  impl_->bag.write(topic, bag_time(t_s), m);
}

void Writer::close() { impl_->bag.close(); }

struct Reader::Impl {
  rosbag::Bag bag;
  std::map<std::string, std::vector<rosbag::MessageInstance>> where;
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw Unindexed("it has no index (a recording cut short; `rosbag reindex` may mend it)");
  } catch (const std::exception& e) {
    // A bag's first line is its magic: with it, the rest is damaged or cut short.
    char magic[9] = {};
    std::ifstream(path, std::ios::binary).read(magic, sizeof magic);
    const bool bag_header = std::string(magic, sizeof magic) == "#ROSBAG V";
    throw Refused(std::string(bag_header ? "a truncated or damaged bag (" : "not a ROS 1 bag (") + e.what() + ")");
  }
}

Reader::~Reader() = default;

std::vector<std::string> Reader::topics() const {
  rosbag::View view(impl_->bag);
  std::vector<std::string> names;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) names.push_back(c->topic);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::optional<std::string> Reader::type_of(const std::string& topic) const {
  rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
  for (const rosbag::ConnectionInfo* c : view.getConnections()) return c->datatype;
  return std::nullopt;
}

namespace {

sensor_msgs::Image::ConstPtr image_of(const rosbag::MessageInstance& m) {
  sensor_msgs::Image::ConstPtr img;
  try {
    img = m.instantiate<sensor_msgs::Image>();
  } catch (const std::exception& e) {
    throw Refused(std::string("a message that does not decode (") + e.what() + ")");
  }
  if (!img) throw Refused("a message that is not a sensor_msgs/Image");
  return img;
}

}  // namespace

std::vector<ImageHeader> Reader::images(const std::string& topic) {
  std::vector<ImageHeader> out;
  auto& where = impl_->where[topic];
  where.clear();
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      const auto img = image_of(m);
      out.push_back({img->header.stamp.toSec(), img->encoding, static_cast<int>(img->width),
                     static_cast<int>(img->height), img->is_bigendian != 0, img->step, img->data.size()});
      where.push_back(m);
    }
  } catch (const Refused&) {
    throw;
  } catch (const std::exception& e) {
    throw Refused(std::string("a damaged bag (") + e.what() + ")");
  }
  return out;
}

cv::Mat Reader::pixels(const std::string& topic, std::size_t i, int cv_type) const {
  sensor_msgs::Image::ConstPtr img;
  try {
    img = image_of(impl_->where.at(topic).at(i));
  } catch (const Refused&) {
    throw;
  } catch (const std::exception& e) {
    throw Refused(std::string("a damaged bag (") + e.what() + ")");
  }
  // The rows as they are (a step may pad them); the reader checked the sizes.
  const cv::Mat wrapped(static_cast<int>(img->height), static_cast<int>(img->width), cv_type,
                        const_cast<std::uint8_t*>(img->data.data()), img->step);
  return wrapped.clone();
}

}  // namespace lavender::bag::ros_io
