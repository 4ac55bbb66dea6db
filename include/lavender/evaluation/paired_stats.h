// Statistics of paired results: the same runs (same plan, same seeds) of a
// base and a candidate, run by run (docs/evaluation.md#statistics).
//
// Pure functions on values; the bootstrap draws from lavender::Rng with the
// seed it is given, so the same inputs give the same interval everywhere.
#pragma once

#include <cstdint>
#include <vector>

namespace lavender::evaluation {

// The resamples a bootstrap interval is made of unless told otherwise.
inline constexpr int kBootstrapResamples = 10000;
// The seed `lavender compare` draws its resamples from (a stream per group of
// runs, Rng::stream(group name)): fixed, so that a comparison is repeatable.
inline constexpr std::uint64_t kBootstrapSeed = 28;

// Exact McNemar test on a paired success table: `lost` runs succeeded in the
// base and fail in the candidate (b), `gained` the other way round (c). The
// two-sided exact binomial p-value on the n = b + c discordant pairs under
// H0 "either direction is as likely" (Binomial(n, 1/2)):
//   p = min(1, 2 * sum_{k=0}^{min(b,c)} C(n, k) / 2^n);   p = 1 for n = 0.
// Throws std::invalid_argument for a negative count.
double mcnemar_exact_p(int lost, int gained);

// A confidence interval for a mean.
struct Interval {
  double mean = 0;   // of the values themselves
  double lo = 0;     // lower bound
  double hi = 0;     // upper bound
};

// The percentile bootstrap interval of the mean of `values` at `confidence`
// (in (0, 1)): `resamples` resamples of n values drawn with replacement
// (indices from Rng(seed).uniform_int(0, n - 1), in order), each one's mean;
// lo and hi are the (1 - confidence) / 2 and (1 + confidence) / 2 quantiles
// of those means (linear interpolation between order statistics: position
// q * (resamples - 1) in the sorted means). One value gives [v, v]. Throws
// std::invalid_argument for no values, resamples < 1 or a confidence outside (0, 1).
Interval bootstrap_mean_interval(const std::vector<double>& values, double confidence, int resamples,
                                 std::uint64_t seed);

// The q-quantile (q in [0, 1]) of sorted values by linear interpolation at
// position q * (n - 1). Throws std::invalid_argument when empty.
double quantile_sorted(const std::vector<double>& sorted, double q);

}  // namespace lavender::evaluation
