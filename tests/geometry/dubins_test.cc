#include "lavender/geometry/dubins.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace lavender::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_pose_near(const Pose2& a, const Pose2& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(wrap_angle(a.yaw - b.yaw), 0.0, tol);
}

TEST(Dubins, EveryWordThatExistsEndsAtTheGoal) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> xy(-4, 4), yaw(-kPi, kPi);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Pose2 from{xy(gen), xy(gen), yaw(gen)}, to{xy(gen), xy(gen), yaw(gen)};
    for (DubinsWord w : {DubinsWord::kLSL, DubinsWord::kRSR, DubinsWord::kLSR, DubinsWord::kRSL, DubinsWord::kRLR,
                         DubinsWord::kLRL}) {
      const auto path = dubins_path(from, to, 0.8, w);
      if (!path) continue;
      ++checked;
      SCOPED_TRACE(std::string(dubins_word_name(w)) + " trial " + std::to_string(trial));
      for (double l : path->lengths_m) EXPECT_GE(l, 0.0);
      expect_pose_near(path->pose_at(path->length_m()), to, 1e-9);
      expect_pose_near(path->pose_at(0), from, 1e-12);
    }
  }
  EXPECT_GT(checked, 800);  // the four CSC words exist almost always
}

TEST(Dubins, AUTurnBetweenNeighbouringCorridorsIsASemicircle) {
  // Out of one corridor along +x, back into the next one 1.3 m to the left.
  const Pose2 from{10, 0, 0}, to{10, 1.3, kPi};
  const DubinsPath path = shortest_dubins_path(from, to, 0.65);
  EXPECT_EQ(path.word == DubinsWord::kLSL || path.word == DubinsWord::kLRL, true) << dubins_word_name(path.word);
  EXPECT_NEAR(path.length_m(), kPi * 0.65, 1e-9);
  // It reaches no farther than one radius past the turning line.
  double max_x = 0;
  for (const auto& p : path.sample(0.05)) max_x = std::max(max_x, p.x());
  EXPECT_NEAR(max_x, 10.65, 1e-3);
}

TEST(Dubins, AWiderTurnHasAStraightAcrossTheHeadland) {
  const Pose2 from{10, 0, 0}, to{10, -2.6, kPi};  // two corridors to the right
  const DubinsPath path = shortest_dubins_path(from, to, 0.65);
  EXPECT_EQ(path.word, DubinsWord::kRSR);
  EXPECT_NEAR(path.lengths_m[1], 2.6 - 1.3, 1e-9);
  EXPECT_NEAR(path.length_m(), kPi * 0.65 + 1.3, 1e-9);
}

TEST(Dubins, SamplesAreDenseAndEndAtBothEnds) {
  const Pose2 from{0, 0, 0.3}, to{3, 2, -1.0};
  const DubinsPath path = shortest_dubins_path(from, to, 1.0);
  const auto points = path.sample(0.1);
  ASSERT_GE(points.size(), 2u);
  EXPECT_NEAR(points.front().x(), 0, 1e-12);
  EXPECT_NEAR(points.back().x(), 3, 1e-9);
  EXPECT_NEAR(points.back().y(), 2, 1e-9);
  for (std::size_t k = 1; k < points.size(); ++k) EXPECT_LE((points[k] - points[k - 1]).norm(), 0.1 + 1e-9);
}

TEST(Dubins, ARadiusOfZeroIsRefused) {
  EXPECT_THROW(shortest_dubins_path({}, {1, 0, 0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace lavender::geometry
