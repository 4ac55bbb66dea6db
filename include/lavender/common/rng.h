// A small, explicitly seeded random generator with its own distributions.
//
// The standard library's distributions are implementation-defined, so the
// same seed can give different worlds on different standard libraries. This
// generator (SplitMix64 seeding xoshiro256**) and its distributions are
// specified here, so a run is a function of its seed everywhere.
// Nothing in the project uses a global or clock-seeded generator.
#pragma once

#include <cstdint>
#include <string_view>

namespace lavender {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  // An independent generator for a named purpose ("plants", "weeds"...):
  // adding draws to one stream never shifts another.
  Rng stream(std::string_view name) const;

  std::uint64_t next_u64();
  double uniform();                        // [0, 1)
  double uniform(double lo, double hi);    // [lo, hi)
  int uniform_int(int lo, int hi);         // [lo, hi], inclusive
  double normal(double mean, double stddev);
  bool bernoulli(double p);

 private:
  std::uint64_t s_[4];
  std::uint64_t seed_;
};

}  // namespace lavender
