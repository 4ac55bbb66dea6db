// Corridor orders and routes on field layouts (field::generate_layout: the
// geometry generate_field gives, without drawing plants).
#include "lavender/mission/route.h"

#include <cmath>
#include <functional>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/field/generator.h"
#include "lavender/mission/headland.h"

namespace lavender::mission {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// `arc_radius` > 0: rows curving left on an arc of that radius.
field::Field layout(int rows, double length, double pitch, double headland, double arc_radius = 0) {
  field::WorldSpec spec;
  spec.name = "test";
  spec.rows.count = rows;
  spec.rows.length_m = length;
  spec.rows.pitch_m = pitch;
  spec.rows.headland_m = headland;
  if (arc_radius > 0) {
    spec.rows.curvature.kind = "arc";
    spec.rows.curvature.radius_m = arc_radius;
  }
  return field::generate_layout(spec);
}

CoverageParams pattern(const std::string& name, int first = 0, int count = 0) {
  CoverageParams p;
  p.pattern = name;
  p.first = first;
  p.count = count;
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CorridorOrder, SerpentineTakesThemInTurn) {
  EXPECT_THAT(corridor_order(pattern("serpentine"), 4, "s.yaml"), ElementsAre(0, 1, 2, 3));
  EXPECT_THAT(corridor_order(pattern("serpentine", 1, 2), 4, "s.yaml"), ElementsAre(1, 2));
}

TEST(CorridorOrder, SkipGoesOutEveryOtherOneAndComesBackThroughTheRest) {
  EXPECT_THAT(corridor_order(pattern("skip"), 6, "s.yaml"), ElementsAre(0, 2, 4, 5, 3, 1));
  EXPECT_THAT(corridor_order(pattern("skip"), 5, "s.yaml"), ElementsAre(0, 2, 4, 3, 1));
  EXPECT_THAT(corridor_order(pattern("skip", 2, 3), 9, "s.yaml"), ElementsAre(2, 4, 3));
}

TEST(CorridorOrder, AListIsTakenAsItIs) {
  CoverageParams p;
  p.corridors = {3, 0, 1};
  EXPECT_THAT(corridor_order(p, 4, "s.yaml"), ElementsAre(3, 0, 1));
}

TEST(CorridorOrder, BadOrdersNameTheFileTheKeyAndTheRule) {
  CoverageParams listed;
  listed.corridors = {0, 4};
  EXPECT_THAT(error_of([&] { corridor_order(listed, 4, "s.yaml"); }),
              HasSubstr("s.yaml: coverage.corridors: lists corridor 4 but the field has 4 corridors (0 to 3)"));
  listed.corridors = {1, 1};
  EXPECT_THAT(error_of([&] { corridor_order(listed, 4, "s.yaml"); }), HasSubstr("lists corridor 1 twice"));
  EXPECT_THAT(error_of([&] { corridor_order(pattern("serpentine", 5), 4, "s.yaml"); }), HasSubstr("coverage.first"));
  EXPECT_THAT(error_of([&] { corridor_order(pattern("serpentine", 2, 3), 4, "s.yaml"); }),
              HasSubstr("coverage.count: 3 corridors from 2 run past the last one"));
  EXPECT_THAT(error_of([&] { corridor_order(pattern("serpentine", 0, 2), 1, "s.yaml"); }),
              HasSubstr("but the field has 1 corridor (0)"));
}

TEST(Route, EntryMetricsBeyondACorridorsEndAreRefused) {
  const field::Field f = layout(4, 10, 1.5, 5);
  CoverageParams p = pattern("serpentine");
  p.entry_check_m = 10;
  EXPECT_THAT(error_of([&] { plan_route(f, p, "s.yaml"); }),
              HasSubstr("s.yaml: coverage.entry_check_m: 10 m must lie inside each corridor, but corridor 0 is 10 m long"));
  p.entry_check_m = 9.5;
  EXPECT_NO_THROW(plan_route(f, p, "s.yaml"));
}

TEST(Route, WaypointsOnAStraightFieldComeFromTheCorridorEnds) {
  const field::Field f = layout(4, 10, 1.5, 5);
  const CoverageParams p = pattern("serpentine");
  const Route route = plan_route(f, p, "s.yaml");
  ASSERT_EQ(route.legs.size(), 3u);
  ASSERT_EQ(route.turns.size(), 2u);
  // Directions alternate, and each leg's centerline runs its way.
  EXPECT_EQ(route.legs[0].direction, 1);
  EXPECT_EQ(route.legs[1].direction, -1);
  EXPECT_NEAR(route.legs[1].centerline.point_at(0).x(), 10, 1e-9);
  EXPECT_NEAR(route.legs[1].centerline.point_at(0).y(), 2.25, 1e-9);
  // The first turn starts at corridor 0's end and hands over entry_offset_m
  // before corridor 1's start (its end at x = 10), heading back along -x.
  const Turn& t = route.turns[0];
  EXPECT_NEAR(t.path.point_at(0).x(), 10, 1e-9);
  EXPECT_NEAR(t.path.point_at(0).y(), 0.75, 1e-9);
  EXPECT_NEAR(t.handover.x, 10 + p.headland.entry_offset_m, 1e-9);
  EXPECT_NEAR(t.handover.y, 2.25, 1e-9);
  EXPECT_NEAR(std::abs(t.handover.yaw), std::numbers::pi, 1e-9);
  EXPECT_NEAR(t.path.point_at(t.handover_s).x(), t.handover.x, 1e-6);
  EXPECT_NEAR(t.path.point_at(t.handover_s).y(), t.handover.y, 1e-6);
  EXPECT_DOUBLE_EQ(t.exit_s, p.headland.exit_m);
  // Neighbours 1.5 m apart: a U-turn of half that radius, no farther out
  // than the turn line plus the radius.
  EXPECT_NEAR(t.radius_m, 0.75, 1e-9);
  const double turn_line = std::max(p.headland.exit_m, p.headland.entry_offset_m + p.headland.approach_m);
  double max_x = 0;
  for (const auto& q : t.path.points()) max_x = std::max(max_x, q.x());
  EXPECT_NEAR(max_x, 10 + turn_line + 0.75, 0.01);
  // The second turn is at the row start (x = 0), to corridor 2.
  EXPECT_NEAR(route.turns[1].handover.x, -p.headland.entry_offset_m, 1e-9);
  EXPECT_NEAR(route.turns[1].handover.y, 3.75, 1e-9);
}

TEST(Route, WaypointsOnACurvedFieldFollowItsCenterlines) {
  const field::Field f = layout(3, 12, 1.4, 6, 30);
  const Route route = plan_route(f, pattern("serpentine"), "s.yaml");
  const Turn& t = route.turns[0];
  const auto& next = f.corridors[1].centerline;
  const Eigen::Vector2d end = next.point_at(next.length()), tangent = next.tangent_at(next.length());
  // The hand-over lies on corridor 1's axis past its end (where leg 1 starts), heading into it.
  const Eigen::Vector2d expected = end + 0.8 * tangent;
  EXPECT_NEAR(t.handover.x, expected.x(), 1e-9);
  EXPECT_NEAR(t.handover.y, expected.y(), 1e-9);
  EXPECT_NEAR(geometry::wrap_angle(t.handover.yaw - std::atan2(-tangent.y(), -tangent.x())), 0.0, 1e-9);
  const auto& first = f.corridors[0].centerline;
  EXPECT_NEAR((t.path.point_at(0) - first.point_at(first.length())).norm(), 0.0, 1e-9);
}

TEST(Route, ANarrowHeadlandShortensTheApproachBeforeTheRadius) {
  const CoverageParams p = pattern("serpentine");
  const double reach = footprint_reach(p.headland.dwa), margin = p.headland.edge_margin_m;
  // 4 m: the approach gives way so that the U-turn keeps its radius.
  const Turn four = plan_route(layout(3, 10, 1.5, 4), p, "s.yaml").turns[0];
  EXPECT_NEAR(four.radius_m, 0.75, 1e-9);
  EXPECT_NEAR(four.approach_m, 4 - reach - margin - 0.75 - p.headland.entry_offset_m, 1e-9);
  EXPECT_LT(four.approach_m, p.headland.approach_m);
  // 3.3 m: the approach is at its least, and the radius takes what is left.
  const Turn narrow = plan_route(layout(3, 10, 1.5, 3.3), p, "s.yaml").turns[0];
  EXPECT_DOUBLE_EQ(narrow.approach_m, p.headland.min_approach_m);
  EXPECT_NEAR(narrow.radius_m, 3.3 - (p.headland.entry_offset_m + p.headland.min_approach_m) - reach - margin, 1e-9);
  // 5 m: everything as configured.
  const Turn wide = plan_route(layout(3, 10, 1.5, 5), p, "s.yaml").turns[0];
  EXPECT_DOUBLE_EQ(wide.approach_m, p.headland.approach_m);
}

TEST(Route, ATurnTooTightForTheHeadlandIsRefusedNamingTheKeys) {
  const field::Field narrow = layout(4, 10, 1.5, 2.5);
  const std::string e = error_of([&] { plan_route(narrow, pattern("serpentine"), "s.yaml"); });
  EXPECT_THAT(e, HasSubstr("s.yaml: coverage.headland: the turn from corridor 0 to corridor 1"));
  EXPECT_THAT(e, HasSubstr("rows.headland_m"));
}

TEST(Route, ATurnOffTheFieldIsRefused) {
  // A skip turn from the last corridor outwards would leave the terrain:
  // here a wide fixed radius takes the turn past the field's side.
  const field::Field f = layout(3, 10, 1.5, 5);
  CoverageParams p = pattern("serpentine");
  p.headland.turn_radius_m = 1.6;
  EXPECT_THAT(error_of([&] { plan_route(f, p, "s.yaml"); }), HasSubstr("leaves the field"));
}

}  // namespace
}  // namespace lavender::mission
