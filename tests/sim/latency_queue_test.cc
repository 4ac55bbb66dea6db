#include "lavender/sim/latency_queue.h"

#include <gtest/gtest.h>

namespace lavender::sim {
namespace {

double v_of(const std::optional<physics::DriveCommand>& c) { return c ? c->v_mps : -1; }

TEST(LatencyQueue, WithoutLatencyACommandIsInForceTheTickItIsDecided) {
  LatencyQueue q(0);
  q.push(5, {0.5, 0.1});
  const auto due = q.take_due(5);
  ASSERT_TRUE(due);
  EXPECT_EQ(due->v_mps, 0.5);
  EXPECT_EQ(due->omega_radps, 0.1);
  EXPECT_EQ(q.size(), 0u);
  EXPECT_FALSE(q.take_due(6));
}

TEST(LatencyQueue, ACommandWaitsItsLatency) {
  LatencyQueue q(3);
  q.push(16, {0.7, 0});
  for (std::int64_t tick = 16; tick < 19; ++tick) EXPECT_FALSE(q.take_due(tick)) << tick;
  EXPECT_EQ(v_of(q.take_due(19)), 0.7);
  EXPECT_EQ(q.size(), 0u);
}

TEST(LatencyQueue, CommandsComeInOrderAndLaterOnesStayQueued) {
  LatencyQueue q(20);  // longer than the 16 ticks between frames
  q.push(0, {0.1, 0});
  q.push(16, {0.2, 0});
  EXPECT_FALSE(q.take_due(19));
  EXPECT_EQ(v_of(q.take_due(20)), 0.1);
  EXPECT_EQ(q.size(), 1u);
  q.push(32, {0.3, 0});
  EXPECT_EQ(v_of(q.take_due(36)), 0.2);
  EXPECT_EQ(v_of(q.take_due(52)), 0.3);
}

TEST(LatencyQueue, OfSeveralDueAtOnceTheLastIsInForce) {
  // A caller that skipped ticks: every due command leaves, the newest rules.
  LatencyQueue q(2);
  q.push(0, {0.1, 0});
  q.push(1, {0.2, 0});
  q.push(5, {0.3, 0});
  EXPECT_EQ(v_of(q.take_due(4)), 0.2);
  EXPECT_EQ(q.size(), 1u);
}

}  // namespace
}  // namespace lavender::sim
