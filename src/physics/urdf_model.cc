#include "lavender/physics/urdf_model.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "lavender/common/error.h"
#include "lavender/config/visit.h"
#include "lavender/io/files.h"
#include "urdf_joint_graph.h"

namespace lavender::physics {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& element, const std::string& what) {
  throw InputError(file.string() + ": " + element + ": " + what);
}

// urdfdom reports parse errors only through console_bridge; this collects them
// so that the InputError can carry them. console_bridge's handler is global,
// hence the lock.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines.push_back(text);
  }
  std::vector<std::string> lines;
};

urdf::ModelInterfaceSharedPtr parse_quietly(const std::string& xml, std::vector<std::string>& messages) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  messages = std::move(handler.lines);
  return model;
}

// Files exported from xacro without an environment keep `$(optenv NAME
// default)` (the Husky in bullet3's data does); xacro would substitute the
// default when NAME is unset, and so do we, without reading the environment
// (a run must not depend on it). Any other `$(...)` or a xacro element means
// the file was never expanded.
std::string expand_optenv(const fs::path& file, std::string xml) {
  if (xml.find("<xacro:") != std::string::npos) {
    fail(file, "<xacro:...>", "xacro macros are not expanded; run xacro first");
  }
  std::size_t at = 0;
  while ((at = xml.find("$(", at)) != std::string::npos) {
    const std::size_t end = xml.find(')', at);
    if (end == std::string::npos) fail(file, "\"$(\"", "unterminated substitution");
    const std::string expr = xml.substr(at + 2, end - at - 2);
    std::istringstream words(expr);
    std::string verb, name;
    words >> verb >> name;
    if (verb != "optenv" || name.empty()) {
      fail(file, "\"$(" + expr + ")\"", "xacro substitution not expanded; run xacro first");
    }
    std::string rest;
    std::getline(words, rest);
    rest.erase(0, rest.find_first_not_of(' '));
    xml.replace(at, end - at + 1, rest);
    at += rest.size();
  }
  return xml;
}

// `element` names the pose's owner for the message about a non-finite value.
Eigen::Isometry3d to_isometry(const fs::path& file, const std::string& element, const urdf::Pose& p) {
  const Eigen::Vector4d q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  const Eigen::Vector3d xyz(p.position.x, p.position.y, p.position.z);
  if (!xyz.allFinite() || !q.allFinite()) fail(file, element, "origin: xyz and rpy must be finite numbers");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

fs::path resolve_mesh(const fs::path& urdf_file, const std::string& uri, const UrdfOptions& options,
                      const std::string& element) {
  constexpr std::string_view kPackage = "package://";
  constexpr std::string_view kFile = "file://";
  fs::path found;
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0) fail(urdf_file, element, "malformed package URI \"" + uri + "\"");
    const std::string package = rest.substr(0, slash);
    const fs::path inside = rest.substr(slash + 1);
    std::vector<fs::path> candidates;
    // ROS layout: <package>/urdf/robot.urdf next to <package>/meshes/...
    for (fs::path dir = fs::absolute(urdf_file).parent_path(); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == package) candidates.push_back(dir / inside);
      if (dir == dir.root_path()) break;
    }
    for (const auto& root : options.package_paths) candidates.push_back(root / package / inside);
    for (const auto& c : candidates) {
      if (fs::is_regular_file(c)) return c;
    }
    fail(urdf_file, element,
         "mesh \"" + uri + "\" not found: no folder named \"" + package +
             "\" above the URDF or in the package paths");
  } else if (uri.rfind(kFile, 0) == 0) {
    found = uri.substr(kFile.size());
  } else if (uri.find("://") != std::string::npos) {
    fail(urdf_file, element, "unsupported mesh URI scheme in \"" + uri + "\"");
  } else {
    found = fs::path(uri).is_absolute() ? fs::path(uri) : urdf_file.parent_path() / uri;
  }
  std::error_code ec;
  if (!fs::exists(found, ec)) {
    fail(urdf_file, element, "mesh \"" + uri + "\" not found (looked for " + found.string() + ")");
  }
  try {
    io::check_input_file(found, "mesh file");
  } catch (const InputError& e) {
    fail(urdf_file, element, "mesh \"" + uri + "\": " + e.what());
  }
  return found;
}

Shape to_shape(const fs::path& file, const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
               const UrdfOptions& options, const std::string& element) {
  if (!g) fail(file, element, "missing <geometry>");
  Shape s;
  s.link_from_shape = to_isometry(file, element, origin);
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      s.kind = ShapeKind::kBox;
      s.size = {b.dim.x, b.dim.y, b.dim.z};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      s.kind = ShapeKind::kCylinder;
      s.size = {c.radius, c.radius, c.length};
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& c = static_cast<const urdf::Sphere&>(*g);
      s.kind = ShapeKind::kSphere;
      s.size = Eigen::Vector3d::Constant(c.radius);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      s.kind = ShapeKind::kMesh;
      s.mesh_file = resolve_mesh(file, m.filename, options, element);
      s.mesh_scale = {m.scale.x, m.scale.y, m.scale.z};
      if (!s.mesh_scale.allFinite() || (s.mesh_scale.array() == 0).any()) {
        fail(file, element, "mesh scale must be finite and non-zero");
      }
      return s;
    }
  }
  if (!(s.size.array() > 0).all() || !s.size.allFinite()) fail(file, element, "geometry sizes must be finite and > 0");
  return s;
}

// The values the physics divides by or integrates with: a mass, and an
// inertia tensor that some body can have (positive diagonal, principal
// moments positive and each at most the sum of the other two).
void check_inertial(const fs::path& file, const std::string& link, const urdf::Inertial& inertial,
                    const Eigen::Matrix3d& tensor) {
  if (!(inertial.mass > 0)) fail(file, link, "inertial.mass: must be > 0, got " + config::describe(inertial.mass));
  if (!std::isfinite(inertial.mass)) fail(file, link, "inertial.mass: must be finite, got " + config::describe(inertial.mass));
  if (!tensor.allFinite()) fail(file, link, "inertial.inertia: every value must be a finite number");
  const char* diagonal[] = {"ixx", "iyy", "izz"};
  for (int i = 0; i < 3; ++i) {
    if (!(tensor(i, i) > 0)) {
      fail(file, link, std::string("inertial.inertia.") + diagonal[i] + ": must be > 0, got " + config::describe(tensor(i, i)));
    }
  }
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor).eigenvalues();
  const std::string shown = config::describe(std::vector<double>{moments.x(), moments.y(), moments.z()});
  if (!(moments.minCoeff() > 0)) {
    fail(file, link, "inertial.inertia: must be positive definite, principal moments " + shown);
  }
  // Moments printed to four digits can miss the equality of a flat body
  // (izz = ixx + iyy) by a few 1e-4 of it; more than that is a wrong value.
  const double slack = 1e-3 * moments.maxCoeff();
  if (moments.maxCoeff() > moments.sum() - moments.maxCoeff() + slack) {
    fail(file, link, "inertial.inertia: principal moments " + shown +
                         " break the triangle inequality: each must be <= the sum of the other two");
  }
}

// Depth-first from the root so that every joint's parent comes before it.
void order_links(const urdf::LinkConstSharedPtr& link, std::vector<urdf::LinkConstSharedPtr>& out) {
  out.push_back(link);
  for (const auto& child : link->child_links) order_links(child, out);
}

}  // namespace

int RobotModel::find_link(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::parent_joint(int link) const {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].child == link) return static_cast<int>(j);
  }
  return -1;
}

Eigen::Isometry3d RobotModel::base_from_link(int link) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int j = parent_joint(link); j >= 0; j = parent_joint(joints[j].parent)) {
    t = joints[j].parent_from_joint * t;
  }
  return t;
}

RobotModel load_urdf(const fs::path& file, const UrdfOptions& options) {
  const std::string xml = expand_optenv(file, io::read_file(file, "URDF file"));

  detail::check_joint_graph(xml, file);
  std::vector<std::string> messages;
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_quietly(xml, messages);
  if (!urdf_model) {
    std::string why;
    for (const auto& m : messages) why += (why.empty() ? "" : "; ") + m;
    fail(file, "<robot>", "not a valid URDF" + (why.empty() ? std::string() : ": " + why));
  }

  // urdfdom keeps only the last of two joints naming the same child; a link
  // with two parents closes a kinematic chain, which a tree of rigid bodies
  // and hinges cannot represent.
  for (const auto& [name, joint] : urdf_model->joints_) {
    const auto child = urdf_model->getLink(joint->child_link_name);
    if (child && child->parent_joint && child->parent_joint->name != name) {
      fail(file, "joint \"" + name + "\"",
           "link \"" + joint->child_link_name + "\" already has parent joint \"" + child->parent_joint->name +
               "\": closed kinematic chains are not supported");
    }
  }

  RobotModel model;
  model.name = urdf_model->getName();
  model.source = file;
  std::vector<urdf::LinkConstSharedPtr> ordered;
  order_links(urdf_model->getRoot(), ordered);

  for (const auto& ul : ordered) {
    Link link;
    link.name = ul->name;
    const std::string where = "link \"" + ul->name + "\"";
    if (ul->inertial) {
      const auto& I = *ul->inertial;
      Eigen::Matrix3d tensor;
      tensor << I.ixx, I.ixy, I.ixz, I.ixy, I.iyy, I.iyz, I.ixz, I.iyz, I.izz;
      check_inertial(file, where, I, tensor);
      link.mass_kg = I.mass;
      const Eigen::Isometry3d link_from_inertial = to_isometry(file, where + " <inertial>", I.origin);
      link.com_in_link = link_from_inertial.translation();
      link.inertia_in_link = link_from_inertial.linear() * tensor * link_from_inertial.linear().transpose();
    }
    for (std::size_t i = 0; i < ul->collision_array.size(); ++i) {
      const auto& c = ul->collision_array[i];
      const std::string element = where + " <collision> " + std::to_string(i + 1);
      Shape s = to_shape(file, c->geometry, c->origin, options, element);
      if (s.kind == ShapeKind::kMesh) {
        fail(file, element, "mesh collision geometry is not supported; use box, cylinder or sphere");
      }
      link.collisions.push_back(std::move(s));
    }
    for (std::size_t i = 0; i < ul->visual_array.size(); ++i) {
      const auto& v = ul->visual_array[i];
      Visual visual;
      visual.shape = to_shape(file, v->geometry, v->origin, options,
                              where + " <visual> " + std::to_string(i + 1));
      if (v->material) {
        const auto& c = v->material->color;
        visual.rgba = {c.r, c.g, c.b, c.a};
      }
      link.visuals.push_back(std::move(visual));
    }
    model.links.push_back(std::move(link));
  }

  for (const auto& ul : ordered) {
    const auto& uj = ul->parent_joint;
    if (!uj) continue;
    const std::string where = "joint \"" + uj->name + "\"";
    Joint joint;
    joint.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::FIXED: joint.kind = JointKind::kFixed; break;
      case urdf::Joint::CONTINUOUS: joint.kind = JointKind::kContinuous; break;
      case urdf::Joint::REVOLUTE: joint.kind = JointKind::kRevolute; break;
      case urdf::Joint::PRISMATIC: fail(file, where, "unsupported joint type \"prismatic\"");
      case urdf::Joint::FLOATING: fail(file, where, "unsupported joint type \"floating\"");
      case urdf::Joint::PLANAR: fail(file, where, "unsupported joint type \"planar\"");
      default: fail(file, where, "unknown joint type");
    }
    if (uj->mimic) fail(file, where + " <mimic>", "mimic joints are not supported");
    joint.parent = model.find_link(uj->parent_link_name);
    joint.child = model.find_link(uj->child_link_name);
    joint.parent_from_joint = to_isometry(file, where, uj->parent_to_joint_origin_transform);
    if (joint.kind != JointKind::kFixed) {
      const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
      if (!axis.allFinite() || !(axis.norm() > 1e-9)) fail(file, where + " <axis>", "axis must be finite and not zero");
      joint.axis = axis.normalized();
    }
    if (const auto& limit = uj->limits) {
      for (const auto& [key, value] : {std::pair{"effort", limit->effort}, {"velocity", limit->velocity}}) {
        if (!std::isfinite(value) || value < 0) {
          fail(file, where, std::string("limit.") + key + ": must be finite and >= 0, got " + config::describe(value));
        }
      }
    }
    if (joint.kind == JointKind::kRevolute) {
      if (!uj->limits) fail(file, where + " <limit>", "a revolute joint needs limits");
      joint.lower_rad = uj->limits->lower;
      joint.upper_rad = uj->limits->upper;
      if (!std::isfinite(joint.lower_rad) || !std::isfinite(joint.upper_rad) || !(joint.lower_rad <= joint.upper_rad)) {
        fail(file, where, "limit: lower must be <= upper, both finite, got lower " + config::describe(joint.lower_rad) +
                              ", upper " + config::describe(joint.upper_rad));
      }
    }
    model.joints.push_back(std::move(joint));
  }
  model.base = 0;

  // A link that moves relative to its parent must carry mass, with the links
  // fixed to it; otherwise the physics has nothing to move.
  for (const auto& joint : model.joints) {
    if (joint.kind == JointKind::kFixed) continue;
    double mass = 0;
    std::vector<int> stack{joint.child};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      mass += model.links[l].mass_kg;
      for (const auto& j : model.joints) {
        if (j.parent == l && j.kind == JointKind::kFixed) stack.push_back(j.child);
      }
    }
    if (!(mass > 0)) {
      fail(file, "link \"" + model.links[joint.child].name + "\"",
           "moves on joint \"" + joint.name + "\" but has no <inertial> mass");
    }
  }

  // Bounds of every collision shape in the base frame.
  model.collision_bounds.setEmpty();
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const Eigen::Isometry3d base_from_link = model.base_from_link(static_cast<int>(l));
    for (const auto& s : model.links[l].collisions) {
      const Eigen::Vector3d half = s.kind == ShapeKind::kBox ? Eigen::Vector3d(0.5 * s.size)
                                   : s.kind == ShapeKind::kCylinder
                                       ? Eigen::Vector3d(s.size.x(), s.size.y(), 0.5 * s.size.z())
                                       : s.size;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d p((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                (corner & 4 ? 1 : -1) * half.z());
        model.collision_bounds.extend(base_from_link * s.link_from_shape * p);
      }
    }
  }

  // Wheels: continuous joints about the lateral axis with a round child.
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    if (joint.kind != JointKind::kContinuous) continue;
    const Eigen::Isometry3d base_from_joint = model.base_from_link(joint.child);
    const Eigen::Vector3d axis_in_base = base_from_joint.linear() * joint.axis;
    if (std::abs(axis_in_base.y()) < 0.99) continue;
    double radius = 0;
    for (const auto& s : model.links[joint.child].collisions) {
      const Eigen::Vector3d shape_axis = s.link_from_shape.linear().col(2);
      if (s.kind == ShapeKind::kSphere ||
          (s.kind == ShapeKind::kCylinder && std::abs(shape_axis.dot(joint.axis)) > 0.99)) {
        radius = std::max(radius, s.size.x());
      }
    }
    if (radius <= 0) continue;
    Wheel wheel;
    wheel.joint = static_cast<int>(j);
    wheel.centre_in_base = base_from_joint.translation();
    wheel.left = wheel.centre_in_base.y() > 0;
    wheel.radius_m = radius;
    // A positive rotation about +y rolls the contact point backwards: forward.
    wheel.forward_sign = axis_in_base.y() > 0 ? 1 : -1;
    model.wheels.push_back(wheel);
  }
  const auto left = std::count_if(model.wheels.begin(), model.wheels.end(), [](const Wheel& w) { return w.left; });
  const auto right = static_cast<long>(model.wheels.size()) - left;
  if (left == 0 || right == 0) {
    fail(file, "robot \"" + model.name + "\"",
         "no wheels on the " + std::string(left == 0 && right == 0 ? "left or right" : left == 0 ? "left" : "right") +
             " side: a wheel is a continuous joint about the lateral (y) axis whose child link has a "
             "cylinder (along the axis) or sphere collision");
  }
  double y_left = 0, y_right = 0, radius = 0, x_min = 1e9, x_max = -1e9;
  for (const auto& w : model.wheels) {
    (w.left ? y_left : y_right) += w.centre_in_base.y();
    radius += w.radius_m;
    x_min = std::min(x_min, w.centre_in_base.x());
    x_max = std::max(x_max, w.centre_in_base.x());
  }
  model.track_m = y_left / left - y_right / right;
  model.wheel_radius_m = radius / model.wheels.size();
  model.wheelbase_m = x_max - x_min;
  return model;
}

}  // namespace lavender::physics
