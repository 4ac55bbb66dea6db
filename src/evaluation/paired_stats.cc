#include "lavender/evaluation/paired_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lavender/common/rng.h"

namespace lavender::evaluation {

double mcnemar_exact_p(int lost, int gained) {
  if (lost < 0 || gained < 0) throw std::invalid_argument("mcnemar_exact_p: counts must be >= 0");
  const int n = lost + gained, k_max = std::min(lost, gained);
  if (n == 0) return 1.0;
  // sum_{k <= k_max} C(n, k) / 2^n, each term from logs so that n in the
  // thousands neither overflows C(n, k) nor underflows 2^-n too early.
  double tail = 0;
  for (int k = 0; k <= k_max; ++k) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) - n * std::log(2.0));
  }
  return std::min(1.0, 2 * tail);
}

double quantile_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) throw std::invalid_argument("quantile_sorted: no values");
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  const double f = pos - static_cast<double>(i);
  return sorted[i] + f * (sorted[i + 1] - sorted[i]);
}

Interval bootstrap_mean_interval(const std::vector<double>& values, double confidence, int resamples,
                                 std::uint64_t seed) {
  if (values.empty()) throw std::invalid_argument("bootstrap_mean_interval: no values");
  if (resamples < 1) throw std::invalid_argument("bootstrap_mean_interval: resamples must be >= 1");
  if (!(confidence > 0 && confidence < 1)) throw std::invalid_argument("bootstrap_mean_interval: confidence must be in (0, 1)");
  const int n = static_cast<int>(values.size());
  double sum = 0;
  for (double v : values) sum += v;
  Interval out;
  out.mean = sum / n;
  Rng rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double s = 0;
    for (int k = 0; k < n; ++k) s += values[static_cast<std::size_t>(rng.uniform_int(0, n - 1))];
    m = s / n;
  }
  std::sort(means.begin(), means.end());
  out.lo = quantile_sorted(means, (1 - confidence) / 2);
  out.hi = quantile_sorted(means, (1 + confidence) / 2);
  return out;
}

}  // namespace lavender::evaluation
