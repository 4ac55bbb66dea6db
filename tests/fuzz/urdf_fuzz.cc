// A robot description through physics::load_urdf, as every run loads the
// Husky: urdfdom's parser, then the project's checks (tree, masses, wheels).
#include "fuzz_input.h"
#include "lavender/physics/urdf_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto file = fuzz::write_input(fuzz::fresh_folder(), "robot.urdf", fuzz::bytes(data, size));
  fuzz::expect_only_input_errors([&] { physics::load_urdf(file); });
  return 0;
}
