// Synthetic results folders for the evaluation tests, written by the
// program's own writers (sim::write_batch_files, sim::sweep_csv).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lavender/io/files.h"
#include "lavender/sim/report.h"
#include "lavender/sim/sweep_report.h"

namespace lavender::evaluation::testing {

// A sweep folder as lavender run writes one: sweep.csv and variant_000/,
// variant_001/... each with its batch files (fewer than 10 variants).
inline std::filesystem::path write_sweep(const std::filesystem::path& dir, const std::vector<sim::VariantResult>& variants,
                                         const nlohmann::json& config_used) {
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const std::string id = "variant_00" + std::to_string(v);
    sim::write_batch_files(dir / id, variants[v].runs, {}, config_used, 1.0, id);
  }
  io::write_file_atomic(dir / "sweep.csv", sim::sweep_csv(variants));
  return dir;
}

}  // namespace lavender::evaluation::testing
