// One 240 Hz physics step of the Husky driving along a corridor of the
// largest shipped field, worlds/tuscania_a.yaml (22 rows x 35 m), and of
// hand-built fields of the same size (a plant every 0.4 m: 1,936 woody
// cores) on a flat or undulating 0.1 m heightfield and on a plane.
#include <benchmark/benchmark.h>

#include "../tests/physics/hand_field.h"
#ifdef LAVENDER_HAVE_FIELD_GENERATOR
#include "lavender/field/generator.h"
#endif
#include "lavender/physics/world.h"

namespace lavender::physics {
namespace {

// Steps the Husky at 1 m/s along corridor 10 of `field`, back to the row
// start every 30 s (set_robot_pose is not timed).
void drive_corridor(benchmark::State& state, const field::Field& field) {
  const RobotModel robot = load_urdf(LAVENDER_SOURCE_DIR "/assets/husky/husky.urdf");
  PhysicsWorld world(field, robot, {}, {});
  const geometry::Pose2 start{0.5, 10.5 * field.row_pitch_m, 0};
  int ticks = 240 * 30;
  for (auto _ : state) {
    if (ticks == 240 * 30) {
      state.PauseTiming();
      world.set_robot_pose(start);
      world.set_command({1.0, 0.0});
      ticks = 0;
      state.ResumeTiming();
    }
    world.step();
    ++ticks;
  }
  state.counters["plants"] = static_cast<double>(field.plants.size());
  state.counters["weeds"] = static_cast<double>(field.weeds.size());
  state.counters["cells"] = static_cast<double>(field.terrain.height_m.size());
}

#ifdef LAVENDER_HAVE_FIELD_GENERATOR
void BM_PhysicsStepTuscaniaA(benchmark::State& state) {
  const field::WorldSpec spec = field::load_world(LAVENDER_SOURCE_DIR "/worlds/tuscania_a.yaml");
  drive_corridor(state, field::generate_field(spec, 1, LAVENDER_SOURCE_DIR "/assets"));
}
BENCHMARK(BM_PhysicsStepTuscaniaA)->Unit(benchmark::kMicrosecond);
#endif

// 0: flat heightfield, 1: undulating (3 cm), 2: the plane z = 0.
void BM_PhysicsStep(benchmark::State& state) {
  field::Field field = testing::hand_rows(22, 35, 1.6, 0.4, state.range(0) == 1 ? 0.03 : 0);
  if (state.range(0) == 2) field.terrain = {};
  drive_corridor(state, field);
}
BENCHMARK(BM_PhysicsStep)->Arg(0)->Arg(1)->Arg(2)->ArgName("terrain")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace lavender::physics
