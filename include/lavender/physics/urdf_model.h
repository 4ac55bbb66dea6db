// A robot description read from a URDF file: links (inertia, collision and
// visual geometry), joints, and the drive geometry the simulator derives from
// them (which joints are wheels, on which side, with which radius).
//
// The model is plain data without Bullet: it is parsed once and shared
// read-only by every run (PhysicsWorld builds its own Bullet bodies from it).
//
// Supported: links with <inertial>, <collision> and <visual> of box,
// cylinder, sphere and (visual only) mesh geometry; fixed, continuous and
// revolute joints. Anything else the physics would have to ignore (prismatic,
// planar and floating joints, mimic joints, collision meshes, a moving link
// without mass) is rejected with an InputError naming the file and the
// element. Closed chains cannot be expressed in URDF; urdfdom's own message
// (a link with two parents) is passed on.
//
// Values are checked here, once, so that no run starts on a robot the
// physics cannot integrate: an <inertial> has a finite mass > 0 and an
// inertia whose diagonal is > 0 and whose principal moments are > 0 and
// satisfy the triangle inequality; joint limits have lower <= upper and
// effort and velocity >= 0; origins, axes and sizes are finite. Every mesh
// must be a readable, non-empty file.
//
// Mesh paths: relative to the URDF's folder, `file://` absolute, or
// `package://NAME/rest`, found under an ancestor folder of the URDF named NAME
// (the ROS package layout) or under one of UrdfOptions::package_paths.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lavender::physics {

enum class ShapeKind { kBox, kCylinder, kSphere, kMesh };

struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents; cylinder: (radius, radius, length along local z); sphere: (radius, radius, radius)
  std::filesystem::path mesh_file;                 // kMesh: resolved, existing file
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d link_from_shape = Eigen::Isometry3d::Identity();
};

struct Visual {
  Shape shape;
  Eigen::Vector4f rgba{0.6f, 0.6f, 0.6f, 1.0f};  // the URDF material's colour, if any
};

struct Link {
  std::string name;
  double mass_kg = 0;                                          // 0: no <inertial>
  Eigen::Vector3d com_in_link = Eigen::Vector3d::Zero();       // centre of mass, link frame
  Eigen::Matrix3d inertia_in_link = Eigen::Matrix3d::Zero();   // about the COM, axes of the link frame, kg m²
  std::vector<Shape> collisions;
  std::vector<Visual> visuals;
};

enum class JointKind { kFixed, kContinuous, kRevolute };

struct Joint {
  std::string name;
  JointKind kind = JointKind::kFixed;
  int parent = -1;                                                 // link index
  int child = -1;                                                  // link index
  Eigen::Isometry3d parent_from_joint = Eigen::Isometry3d::Identity();  // <origin>; the child frame at zero angle
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();                 // unit, joint (= child) frame
  double lower_rad = 0, upper_rad = 0;                             // kRevolute only
};

// A continuous joint whose axis is the base's lateral (y) axis and whose child
// has a round collision shape. Left wheels (y > 0) and right wheels are driven
// as two groups: a skid-steer.
struct Wheel {
  int joint = -1;                      // index into RobotModel::joints
  bool left = false;                   // y > 0 in the base frame
  double radius_m = 0;                 // of its largest cylinder or sphere
  Eigen::Vector3d centre_in_base = Eigen::Vector3d::Zero();
  double forward_sign = 1;             // +1 when a positive joint speed drives the robot forward
};

struct RobotModel {
  std::string name;                    // <robot name>
  std::filesystem::path source;        // the URDF file
  std::vector<Link> links;
  std::vector<Joint> joints;
  int base = 0;                        // the root link: its pose is the robot's pose
  std::vector<Wheel> wheels;           // at least one left and one right
  double track_m = 0;                  // mean lateral distance between left and right wheel centres
  double wheelbase_m = 0;              // longitudinal distance between the outermost wheel axles
  double wheel_radius_m = 0;           // mean over the wheels
  Eigen::AlignedBox3d collision_bounds;// of every collision shape, base frame, joints at zero

  int find_link(const std::string& name) const;    // -1 when absent
  // Pose of a link in the base frame with every joint at zero.
  Eigen::Isometry3d base_from_link(int link) const;
  // The joint whose child is `link`, or -1 for the base.
  int parent_joint(int link) const;
};

struct UrdfOptions {
  std::vector<std::filesystem::path> package_paths;  // folders that hold ROS packages, for package://
};

// Parses and checks a URDF file. Throws InputError naming the file and the
// element for a missing, empty or malformed file, an unsupported feature, a
// bad value, a missing mesh or a robot without wheels on both sides.
RobotModel load_urdf(const std::filesystem::path& file, const UrdfOptions& options = {});

}  // namespace lavender::physics
