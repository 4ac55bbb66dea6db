// A StaticScene is built once per field and shared by every run's
// PhysicsWorld: sharing it must change nothing, bit for bit.
#include "lavender/physics/static_scene.h"

#include <cmath>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hand_field.h"
#include "lavender/common/error.h"
#include "lavender/physics/world.h"

namespace lavender::physics {
namespace {

const RobotModel& husky() {
  static const RobotModel model = load_urdf(LAVENDER_SOURCE_DIR "/assets/husky/husky.urdf");
  return model;
}

// Rows on bumpy ground: the drive below brushes canopies and ends against a
// core, so the terrain, the core tiles and the canopy grid all take part.
const field::Field& rows() {
  static const field::Field f = testing::hand_rows(3, 10, 1.6, 0.4, 0.03);
  return f;
}

struct Tick {
  RobotState state;
  StepEvents events;
};

constexpr int kTicks = 240 * 5;

DriveCommand command_at(int i) { return {0.6 + 0.2 * std::sin(i * 0.01), 0.3 * std::sin(i * 0.004)}; }

void start(PhysicsWorld& w) { w.set_robot_pose({0.5, 0.8, 0.3}); }

Tick step(PhysicsWorld& w, int i) {
  w.set_command(command_at(i));
  w.step();
  return {w.robot_state(), w.events()};
}

std::vector<Tick> drive(PhysicsWorld& w) {
  start(w);
  std::vector<Tick> out;
  for (int i = 0; i < kTicks; ++i) out.push_back(step(w, i));
  return out;
}

// Exact equality: a shared scene must not move a single bit.
void expect_same(const Tick& a, const Tick& b, int i) {
  ASSERT_EQ(a.state.tick, b.state.tick) << "tick " << i;
  ASSERT_EQ(a.state.world_from_base.matrix(), b.state.world_from_base.matrix()) << "tick " << i;
  ASSERT_EQ(a.state.velocity_in_base, b.state.velocity_in_base) << "tick " << i;
  ASSERT_EQ(a.state.angular_velocity_in_base, b.state.angular_velocity_in_base) << "tick " << i;
  ASSERT_EQ(a.state.command_applied.v_mps, b.state.command_applied.v_mps) << "tick " << i;
  ASSERT_EQ(a.state.command_applied.omega_radps, b.state.command_applied.omega_radps) << "tick " << i;
  ASSERT_EQ(a.events.collisions, b.events.collisions) << "tick " << i;
  ASSERT_EQ(a.events.new_brushes, b.events.new_brushes) << "tick " << i;
  ASSERT_EQ(a.events.canopies_touching, b.events.canopies_touching) << "tick " << i;
}

void expect_same(const std::vector<Tick>& a, const std::vector<Tick>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NO_FATAL_FAILURE(expect_same(a[i], b[i], int(i)));
}

// The drive meets everything the scene holds, or the comparisons prove little.
TEST(StaticScene, TheTestDriveBrushesCanopiesAndMeetsACore) {
  PhysicsWorld w(StaticScene::build(rows()), husky(), {}, {});
  const std::vector<Tick> ticks = drive(w);
  bool collided = false;
  for (const Tick& t : ticks) collided = collided || !t.events.collisions.empty();
  EXPECT_TRUE(collided);
  EXPECT_GE(w.total_brushes(), 2);
}

TEST(StaticScene, TwoWorldsOnOneSceneSteppedTogetherStayIdentical) {
  const auto scene = StaticScene::build(rows());
  PhysicsWorld a(scene, husky(), {}, {}), b(scene, husky(), {}, {});
  start(a);
  start(b);
  for (int i = 0; i < kTicks; ++i) {
    const Tick ta = step(a, i);
    const Tick tb = step(b, i);
    ASSERT_NO_FATAL_FAILURE(expect_same(ta, tb, i));
  }
  EXPECT_EQ(a.total_brushes(), b.total_brushes());
}

TEST(StaticScene, AWorldOnAReusedSceneEqualsOneOnAFreshScene) {
  const auto scene = StaticScene::build(rows());
  {
    // Earlier runs on the scene, one of them elsewhere on the field.
    PhysicsWorld used(scene, husky(), {}, {});
    drive(used);
    PhysicsWorld other(scene, husky(), {}, {});
    other.set_robot_pose({6.0, 2.4, 3.0});
    for (int i = 0; i < 480; ++i) step(other, i);
  }
  PhysicsWorld reused(scene, husky(), {}, {});
  PhysicsWorld fresh(rows(), husky(), {}, {});  // builds a scene of its own
  expect_same(drive(reused), drive(fresh));
}

TEST(StaticScene, OutlivesTheFieldItWasBuiltFrom) {
  const auto scene = StaticScene::build(field::Field(rows()));  // the copy dies here
  PhysicsWorld on_copy(scene, husky(), {}, {});
  PhysicsWorld fresh(rows(), husky(), {}, {});
  expect_same(drive(on_copy), drive(fresh));
}

TEST(StaticScene, WorldsOnOneSceneStepOnTheirOwnThreadsAsAlone) {
  const auto scene = StaticScene::build(rows());
  std::vector<Tick> alone;
  {
    PhysicsWorld w(scene, husky(), {}, {});
    alone = drive(w);
  }
  std::vector<Tick> on_thread[2];
  {
    std::vector<std::thread> threads;
    for (auto& out : on_thread) {
      threads.emplace_back([&scene, &out] {
        PhysicsWorld w(scene, husky(), {}, {});
        out = drive(w);
      });
    }
    for (auto& t : threads) t.join();
  }
  for (const auto& out : on_thread) expect_same(out, alone);
}

TEST(StaticScene, RefusesATerrainWithTheWrongNumberOfHeights) {
  field::Field f = rows();
  f.name = "short";
  f.terrain.height_m.pop_back();
  EXPECT_THAT([&] { StaticScene::build(f); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("field \"short\": terrain")));
}

}  // namespace
}  // namespace lavender::physics
