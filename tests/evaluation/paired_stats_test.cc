// paired_stats.h against hand-computed values.
#include "lavender/evaluation/paired_stats.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace lavender::evaluation {
namespace {

TEST(McNemar, ExactTwoSidedBinomialByHand) {
  // b = 1, c = 6: n = 7, P(K <= 1) = (C(7,0) + C(7,1)) / 2^7 = 8 / 128; p = 2 * 8/128 = 0.125.
  // 1e-12: lgamma/exp round at the 1e-15 level for n this small.
  EXPECT_NEAR(mcnemar_exact_p(1, 6), 0.125, 1e-12);
  EXPECT_NEAR(mcnemar_exact_p(6, 1), 0.125, 1e-12);  // symmetric
  // b = 0, c = 5: 2 / 32.
  EXPECT_NEAR(mcnemar_exact_p(0, 5), 0.0625, 1e-12);
  // b = 2, c = 8: n = 10, (1 + 10 + 45) / 1024 * 2 = 112 / 1024.
  EXPECT_NEAR(mcnemar_exact_p(2, 8), 112.0 / 1024, 1e-12);
  // Balanced: the doubled tail passes 1 and is capped; no discordant pairs: 1.
  EXPECT_EQ(mcnemar_exact_p(3, 3), 1.0);
  EXPECT_EQ(mcnemar_exact_p(0, 0), 1.0);
  // Large n stays finite: b = 0, c = 2000 is 2^-1999, below a double: 0.
  EXPECT_GE(mcnemar_exact_p(900, 1100), 0.0);
  EXPECT_LT(mcnemar_exact_p(900, 1100), 1e-5);
  EXPECT_THROW(mcnemar_exact_p(-1, 2), std::invalid_argument);
}

TEST(Quantile, LinearBetweenOrderStatistics) {
  const std::vector<double> v = {1, 2, 4, 8};
  EXPECT_EQ(quantile_sorted(v, 0), 1);
  EXPECT_EQ(quantile_sorted(v, 1), 8);
  EXPECT_DOUBLE_EQ(quantile_sorted(v, 0.5), 3);       // position 1.5: halfway from 2 to 4
  EXPECT_DOUBLE_EQ(quantile_sorted(v, 0.25), 1.75);   // position 0.75
  EXPECT_THROW(quantile_sorted({}, 0.5), std::invalid_argument);
}

TEST(Bootstrap, SeededAndDeterministic) {
  const std::vector<double> d = {-0.02, -0.015, -0.01, 0.004, -0.03, -0.012, 0.001, -0.02};
  const Interval a = bootstrap_mean_interval(d, 0.95, 2000, 7), b = bootstrap_mean_interval(d, 0.95, 2000, 7);
  // Exactly equal: the same seed draws the same resamples.
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_NEAR(a.mean, -0.102 / 8, 1e-15);  // the sum of the eight, by hand
  EXPECT_LT(a.lo, a.mean);
  EXPECT_GT(a.hi, a.mean);
  // Inside the data's range, and a mean of n values is within [min, max].
  EXPECT_GE(a.lo, -0.03);
  EXPECT_LE(a.hi, 0.004);
  const Interval other = bootstrap_mean_interval(d, 0.95, 2000, 8);
  EXPECT_TRUE(other.lo != a.lo || other.hi != a.hi) << "another seed, other resamples";
  // A wider confidence gives a wider interval from the same resamples.
  const Interval wide = bootstrap_mean_interval(d, 0.99, 2000, 7);
  EXPECT_LE(wide.lo, a.lo);
  EXPECT_GE(wide.hi, a.hi);
}

TEST(Bootstrap, ByHandForTwoValues) {
  // Values {0, 1}: a resample's mean is 0, 0.5 or 1 with probability 1/4, 1/2, 1/4;
  // the 2.5 % and 97.5 % quantiles of many resamples are 0 and 1.
  const Interval i = bootstrap_mean_interval({0, 1}, 0.95, 4000, 1);
  EXPECT_EQ(i.mean, 0.5);
  EXPECT_EQ(i.lo, 0);
  EXPECT_EQ(i.hi, 1);
  // One value: no spread.
  const Interval one = bootstrap_mean_interval({0.25}, 0.95, 10, 1);
  EXPECT_EQ(one.lo, 0.25);
  EXPECT_EQ(one.hi, 0.25);
  // All equal: the interval is that value.
  const Interval same = bootstrap_mean_interval({0.5, 0.5, 0.5}, 0.9, 100, 3);
  EXPECT_EQ(same.lo, 0.5);
  EXPECT_EQ(same.hi, 0.5);
}

TEST(Bootstrap, RefusesBadArguments) {
  EXPECT_THROW(bootstrap_mean_interval({}, 0.95, 10, 1), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean_interval({1}, 1.0, 10, 1), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean_interval({1}, 0.95, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace lavender::evaluation
