// shard.json through `lavender merge`'s reading: the manifest, the check
// against itself as a second shard, the search for runs and the report of
// what is missing.
#include "fuzz_input.h"
#include "lavender/campaign/shard.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto& folder = fuzz::fresh_folder();
  fuzz::write_input(folder, "shard.json", fuzz::bytes(data, size));
  fuzz::expect_only_input_errors([&] {
    const auto shards = campaign::read_shards({folder, folder});
    const campaign::Merge merge = campaign::find_runs(shards);
    (void)campaign::merge_report(shards, merge);
  });
  return 0;
}
