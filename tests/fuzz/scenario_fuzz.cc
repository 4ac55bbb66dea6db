// A scenario (scenarios/*.yaml) through campaign::make_plan, as `lavender run`
// reads it: the YAML document, its keys and rules, the sweep and run list
// expanded, and the world each run names (worlds/ of the repository).
#include <cstdlib>

#include "fuzz_input.h"
#include "lavender/campaign/plan.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // World files and the URDF are found from the repository's root, wherever
  // the fuzzer runs.
  setenv("LAVENDER_ROOT", LAVENDER_SOURCE_DIR, 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto file = fuzz::write_input(fuzz::fresh_folder(), "scenario.yaml", fuzz::bytes(data, size));
  fuzz::expect_only_input_errors([&] { campaign::make_plan(file, {}); });
  return 0;
}
