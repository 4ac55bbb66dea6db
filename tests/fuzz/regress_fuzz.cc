// Result files through evaluation::regress, as `lavender regress` reads them: every
// input is compared with itself, once as a summary.json and once as a table.csv.
#include "fuzz_input.h"
#include "lavender/evaluation/regress.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto& folder = fuzz::fresh_folder();
  for (const char* name : {"summary.json", "table.csv"}) {
    const auto file = fuzz::write_input(folder, name, fuzz::bytes(data, size));
    fuzz::expect_only_input_errors([&] { evaluation::regress(file, file, {}); });
  }
  return 0;
}
