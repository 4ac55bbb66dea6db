// A world spec (worlds/*.yaml) through field::load_world, as `lavender field`
// and every scenario read it: the YAML document, then the spec's keys and rules.
#include "fuzz_input.h"
#include "lavender/field/spec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto file = fuzz::write_input(fuzz::fresh_folder(), "world.yaml", fuzz::bytes(data, size));
  fuzz::expect_only_input_errors([&] { field::load_world(file); });
  return 0;
}
