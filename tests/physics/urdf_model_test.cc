#include "lavender/physics/urdf_model.h"

#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lavender/common/error.h"

namespace lavender::physics {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(UrdfModel, LoadsTheProjectsHusky) {
  const RobotModel m = load_urdf(LAVENDER_SOURCE_DIR "/assets/husky/husky.urdf");
  EXPECT_EQ(m.name, "husky");
  EXPECT_EQ(m.links[m.base].name, "base_footprint");
  ASSERT_EQ(m.wheels.size(), 4u);
  EXPECT_NEAR(m.track_m, 0.571, 1e-9);
  EXPECT_NEAR(m.wheelbase_m, 0.512, 1e-9);
  EXPECT_NEAR(m.wheel_radius_m, 0.165, 1e-9);
  const double mass = std::accumulate(m.links.begin(), m.links.end(), 0.0,
                                      [](double sum, const Link& l) { return sum + l.mass_kg; });
  EXPECT_NEAR(mass, 50.0, 1e-9);
  // Published outside size 0.99 x 0.67 x 0.39 m (wheels 0.11 m wide: 0.681).
  EXPECT_NEAR(m.collision_bounds.sizes().x(), 0.99, 1e-6);
  EXPECT_NEAR(m.collision_bounds.sizes().y(), 0.681, 1e-6);
  EXPECT_NEAR(m.collision_bounds.max().z(), 0.39, 1e-6);
  // Wheel inertia given in a frame rotated about x: the axis (y) gets m r² / 2.
  const Link& wheel = m.links[m.joints[m.wheels[0].joint].child];
  EXPECT_NEAR(wheel.inertia_in_link(1, 1), 0.03539, 1e-6);
  const int camera = m.find_link("camera_link");
  ASSERT_GE(camera, 0);
  EXPECT_NEAR(m.base_from_link(camera).translation().z(), 0.55, 1e-9);
  for (const auto& link : m.links) {
    for (const auto& v : link.visuals) {
      if (v.shape.kind == ShapeKind::kMesh) {
        EXPECT_TRUE(fs::exists(v.shape.mesh_file)) << v.shape.mesh_file;
      }
    }
  }
}

class BadUrdf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lavender_urdf_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "meshes");
    std::ofstream(dir_ / "meshes" / "present.ply") << "ply\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& body) {
    const fs::path file = dir_ / name;
    std::ofstream(file) << "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" << body << "\n</robot>\n";
    return file;
  }
  static std::string wheel(const std::string& name, double y, const std::string& type = "continuous") {
    return "<link name=\"" + name + "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" "
           "iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial><collision><origin rpy=\"1.5708 0 0\"/><geometry>"
           "<cylinder radius=\"0.1\" length=\"0.05\"/></geometry></collision></link>"
           "<joint name=\"" + name + "_joint\" type=\"" + type + "\"><parent link=\"base\"/><child link=\"" + name +
           "\"/><origin xyz=\"0 " + std::to_string(y) + " 0\"/><axis xyz=\"0 1 0\"/>"
           "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  }
  static std::string base(const std::string& visual_mesh = "meshes/present.ply") {
    return "<link name=\"base\"><inertial><mass value=\"10\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
           "iyz=\"0\" izz=\"1\"/></inertial><visual><geometry><mesh filename=\"" + visual_mesh +
           "\"/></geometry></visual><collision><geometry><box size=\"0.5 0.3 0.2\"/></geometry></collision></link>";
  }

  fs::path dir_;
};

TEST_F(BadUrdf, TheTemplateLoads) {
  const RobotModel m = load_urdf(write("ok.urdf", base() + wheel("l", 0.2) + wheel("r", -0.2)));
  EXPECT_EQ(m.wheels.size(), 2u);
  EXPECT_NEAR(m.track_m, 0.4, 1e-9);
}

TEST_F(BadUrdf, MalformedXml) {
  const fs::path file = write("malformed.urdf", base() + "<link name=\"oops\">");
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("malformed.urdf"), HasSubstr("<robot>"))));
}

TEST_F(BadUrdf, MissingFile) {
  EXPECT_THAT([&] { load_urdf(dir_ / "absent.urdf"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("absent.urdf")));
}

TEST_F(BadUrdf, MissingMesh) {
  const fs::path file = write("mesh.urdf", base("meshes/absent.stl") + wheel("l", 0.2) + wheel("r", -0.2));
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("mesh.urdf"), HasSubstr("link \"base\" <visual>"),
                                                         HasSubstr("meshes/absent.stl"))));
}

TEST_F(BadUrdf, PackageUriResolvesAgainstPackagePaths) {
  fs::create_directories(dir_ / "pkgs" / "my_robot" / "meshes");
  std::ofstream(dir_ / "pkgs" / "my_robot" / "meshes" / "body.ply") << "ply\n";
  const fs::path file = write("pkg.urdf", base("package://my_robot/meshes/body.ply") + wheel("l", 0.2) + wheel("r", -0.2));
  EXPECT_THROW(load_urdf(file), InputError);  // not found without the package path
  const RobotModel m = load_urdf(file, {{dir_ / "pkgs"}});
  EXPECT_EQ(m.links[0].visuals[0].shape.mesh_file, dir_ / "pkgs" / "my_robot" / "meshes" / "body.ply");
}

TEST_F(BadUrdf, NoWheels) {
  const fs::path file = write("nowheels.urdf", base());
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("nowheels.urdf"), HasSubstr("robot \"r\""), HasSubstr("no wheels"))));
}

TEST_F(BadUrdf, WheelsOnOneSideOnly) {
  const fs::path file = write("oneside.urdf", base() + wheel("l", 0.2) + wheel("l2", 0.3));
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("oneside.urdf"), HasSubstr("right"))));
}

TEST_F(BadUrdf, UnsupportedJointType) {
  const fs::path file = write("prismatic.urdf", base() + wheel("l", 0.2) + wheel("r", -0.2, "prismatic"));
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("prismatic.urdf"), HasSubstr("joint \"r_joint\""), HasSubstr("prismatic"))));
}

TEST_F(BadUrdf, ClosedChainIsRefused) {
  // URDF cannot close a chain: urdfdom refuses a link with two parents.
  const std::string extra =
      "<joint name=\"loop\" type=\"fixed\"><parent link=\"l\"/><child link=\"r\"/></joint>";
  const fs::path file = write("loop.urdf", base() + wheel("l", 0.2) + wheel("r", -0.2) + extra);
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("loop.urdf"), HasSubstr("link \"r\" already has parent joint"))));
}

TEST_F(BadUrdf, JointsThatLoopAreRefusedBeforeUrdfdomBuildsThem) {
  // A link its own parent, and two links each other's: urdfdom's tree of
  // shared pointers would keep the loop alive (urdf_fuzz found the leak).
  const std::string self = "<joint name=\"self\" type=\"fixed\"><parent link=\"l\"/><child link=\"l\"/></joint>";
  EXPECT_THAT([&] { load_urdf(write("self.urdf", base() + wheel("l", 0.2) + wheel("r", -0.2) + self)); },
              ::testing::ThrowsMessage<InputError>(AllOf(
                  HasSubstr("self.urdf: joint \"self\": link \"l\" is its own ancestor: a robot's links must form a tree"))));
  const std::string a = "<link name=\"a\"/><link name=\"b\"/>"
                        "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
                        "<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>";
  EXPECT_THAT([&] { load_urdf(write("pair.urdf", base() + wheel("l", 0.2) + wheel("r", -0.2) + a)); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("pair.urdf: joint \""), HasSubstr("is its own ancestor"))));
}

TEST_F(BadUrdf, UnexpandedXacro) {
  const fs::path file = write("xacro.urdf", base() + "<link name=\"x\"><visual><origin xyz=\"$(arg x) 0 0\"/>"
                                                     "<geometry><box size=\"1 1 1\"/></geometry></visual></link>");
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("xacro.urdf"), HasSubstr("$(arg x)"))));
}

TEST_F(BadUrdf, MovingLinkWithoutMass) {
  const std::string massless =
      "<link name=\"m\"><collision><origin rpy=\"1.5708 0 0\"/><geometry><cylinder radius=\"0.1\" length=\"0.05\"/>"
      "</geometry></collision></link><joint name=\"mj\" type=\"continuous\"><parent link=\"base\"/>"
      "<child link=\"m\"/><axis xyz=\"0 1 0\"/></joint>";
  const fs::path file = write("massless.urdf", base() + wheel("l", 0.2) + wheel("r", -0.2) + massless);
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("massless.urdf"), HasSubstr("link \"m\""))));
}

TEST_F(BadUrdf, CollisionMeshIsRefused) {
  const std::string mesh_collision =
      "<link name=\"c\"><collision><geometry><mesh filename=\"meshes/present.ply\"/></geometry></collision></link>"
      "<joint name=\"cj\" type=\"fixed\"><parent link=\"base\"/><child link=\"c\"/></joint>";
  const fs::path file = write("colmesh.urdf", base() + wheel("l", 0.2) + wheel("r", -0.2) + mesh_collision);
  EXPECT_THAT([&] { load_urdf(file); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("colmesh.urdf"), HasSubstr("link \"c\" <collision>"))));
}

TEST_F(BadUrdf, EmptyFileOrFolder) {
  std::ofstream(dir_ / "empty.urdf").close();
  EXPECT_THAT([&] { load_urdf(dir_ / "empty.urdf"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("empty.urdf: the file is empty")));
  EXPECT_THAT([&] { load_urdf(dir_ / "meshes"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("meshes: is a folder, not a URDF file")));
}

TEST_F(BadUrdf, EmptyMeshOrAFolderForAMesh) {
  std::ofstream(dir_ / "meshes" / "empty.ply").close();
  const fs::path empty = write("empty_mesh.urdf", base("meshes/empty.ply") + wheel("l", 0.2) + wheel("r", -0.2));
  EXPECT_THAT([&] { load_urdf(empty); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("empty_mesh.urdf: link \"base\" <visual> 1: mesh \"meshes/empty.ply\""),
                                                         HasSubstr("empty.ply: the file is empty"))));
  const fs::path folder = write("folder_mesh.urdf", base("meshes") + wheel("l", 0.2) + wheel("r", -0.2));
  EXPECT_THAT([&] { load_urdf(folder); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("folder_mesh.urdf: link \"base\" <visual> 1"),
                                                         HasSubstr("is a folder, not a mesh file"))));
}

// A good robot with one text changed, and the message the change must give.
struct ValueCase {
  std::string name;     // the test's name
  std::string from, to; // the first `from` in the robot becomes `to`
  std::string message;  // what the error must say, after the file's name
};

void PrintTo(const ValueCase& c, std::ostream* out) { *out << c.from << " -> " << c.to; }

class BadValue : public BadUrdf, public ::testing::WithParamInterface<ValueCase> {};

TEST_P(BadValue, IsRefusedNamingTheFileTheElementAndTheRule) {
  const ValueCase& c = GetParam();
  // An arm on a revolute joint, with limits of its own.
  std::string arm = wheel("arm", 0.3, "revolute");
  const std::string limits = "lower=\"-1\" upper=\"1\"";
  arm.replace(arm.find(limits), limits.size(), "lower=\"-0.5\" upper=\"0.5\"");
  std::string body = base() + wheel("l", 0.2) + wheel("r", -0.2) + arm;
  const auto at = body.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  body.replace(at, c.from.size(), c.to);
  const fs::path file = write("bad.urdf", body);
  EXPECT_THAT([&] { load_urdf(file); }, ::testing::ThrowsMessage<InputError>(HasSubstr("bad.urdf: " + c.message)));
}

// The first inertial in the body is the base's (mass 10, unit inertia), the
// first joint limit is that of wheel l; the arm's limits are its own.
INSTANTIATE_TEST_SUITE_P(
    Cases, BadValue,
    ::testing::Values(
        ValueCase{"negative_mass", "<mass value=\"10\"/>", "<mass value=\"-1\"/>",
                  "link \"base\": inertial.mass: must be > 0, got -1"},
        ValueCase{"zero_mass", "<mass value=\"1\"/>", "<mass value=\"0\"/>",
                  "link \"l\": inertial.mass: must be > 0, got 0"},
        ValueCase{"zero_inertia", "ixx=\"1\"", "ixx=\"0\"", "link \"base\": inertial.inertia.ixx: must be > 0, got 0"},
        ValueCase{"negative_inertia", "izz=\"1\"", "izz=\"-2\"", "link \"base\": inertial.inertia.izz: must be > 0, got -2"},
        ValueCase{"inertia_breaks_the_triangle_inequality", "izz=\"1\"", "izz=\"2.5\"",
                  "link \"base\": inertial.inertia: principal moments [1, 1, 2.5] break the triangle inequality"},
        ValueCase{"inertia_not_positive_definite", "ixy=\"0\"", "ixy=\"2\"",
                  "link \"base\": inertial.inertia: must be positive definite"},
        ValueCase{"limits_upside_down", "lower=\"-0.5\" upper=\"0.5\"", "lower=\"0.5\" upper=\"-0.5\"",
                  "joint \"arm_joint\": limit: lower must be <= upper, both finite, got lower 0.5, upper -0.5"},
        ValueCase{"negative_effort", "effort=\"1\"", "effort=\"-3\"",
                  "joint \"l_joint\": limit.effort: must be finite and >= 0, got -3"},
        ValueCase{"negative_velocity", "velocity=\"1\"", "velocity=\"-0.5\"",
                  "joint \"l_joint\": limit.velocity: must be finite and >= 0, got -0.5"},
        ValueCase{"zero_box", "<box size=\"0.5 0.3 0.2\"/>", "<box size=\"0.5 0 0.2\"/>",
                  "link \"base\" <collision> 1: geometry sizes must be finite and > 0"}),
    [](const ::testing::TestParamInfo<ValueCase>& info) { return info.param.name; });

}  // namespace
}  // namespace lavender::physics
