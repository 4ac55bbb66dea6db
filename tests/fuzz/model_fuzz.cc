// A model file through nn::SegmentationModel::load, as the nn segmenter and
// `lavender eval-seg` read one: torch's archive, the header, the weights.
#include "fuzz_input.h"
#include "lavender/nn/model.h"

// libtorch 1.13 leaks miniz's reader state (a few hundred bytes) when its
// archive reader throws from its constructor (a zip without the records of
// a torch archive): the constructor's `init` opens the zip, and the
// destructor that would close it never runs. Nothing of ours can free it;
// the program ends on the InputError anyway. Suppressed by that function
// alone, which needs whole stacks (libtorch has no frame pointers).
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }
extern "C" const char* __lsan_default_suppressions() {
  return "leak:caffe2::serialize::PyTorchStreamReader::init\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto file = fuzz::write_input(fuzz::fresh_folder(), "model.pt", fuzz::bytes(data, size));
  fuzz::expect_only_input_errors([&] { nn::SegmentationModel::load(file); });
  return 0;
}
