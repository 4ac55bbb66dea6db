#include "lavender/sim/scenario.h"

#include <cmath>

namespace lavender::sim {

void Distribution::validate(const config::Checker& c) const {
  if (kind == "uniform" && min > max) c.fail("max", "must be >= min (" + config::describe(min) + ")", max);
}

double Distribution::draw(Rng& rng) const {
  if (kind == "uniform") return rng.uniform(min, max);
  if (kind == "normal") return rng.normal(mean, std);
  return value;
}

void SweepParams::validate(const config::Checker& c) const {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const SweepKey& k = keys[i];
    const std::string at = "keys[" + std::to_string(i) + "]";
    if (k.key.empty()) c.fail(at + ".key", "must name a scenario key", k.key);
    if (k.key.rfind("sweep", 0) == 0 || k.key.rfind("runs", 0) == 0) {
      c.fail(at + ".key", "must not be a sweep or runs key", k.key);
    }
    if (mode == "grid" && k.values.empty()) c.fail(at + ".values", "must list at least one value in grid mode", k.values);
    if (mode == "random" && k.values.empty() && k.min > k.max) c.fail(at + ".max", "must be >= min in random mode", k.max);
  }
}

void ScenarioParams::validate(const config::Checker& c) const {
  if (corridors.empty()) c.fail("corridors", "must list at least one corridor", corridors);
  for (int k : corridors) {
    if (k < 0) c.fail("corridors", "must hold corridor indices >= 0", corridors);
  }
  const double ratio = physics.rate_hz / loop.camera_rate_hz;
  if (ratio < 1 || std::abs(ratio - std::round(ratio)) > 1e-9) {
    c.fail("loop.camera_rate_hz", "must divide physics.rate_hz (" + config::describe(physics.rate_hz) + ") a whole number of times",
           loop.camera_rate_hz);
  }
  if (start.s_m < 0) c.fail("start.s_m", "must be >= 0", start.s_m);
  // results/<name>/: one folder, never a path out of results/.
  if (name == "." || name == ".." || name.find_first_of("/\\") != std::string::npos ||
      name.find('\0') != std::string::npos) {
    c.fail("name", "must be a plain folder name (no '/', not '.' or '..')", name);
  }
}

}  // namespace lavender::sim
