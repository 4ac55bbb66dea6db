#include "lavender/sim/plan_reports.h"

#include <algorithm>

#include "lavender/html/results_report.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/sim/plots.h"
#include "lavender/sim/report.h"

namespace lavender::sim {
namespace fs = std::filesystem;

std::string write_variant_reports(const PlanOutline& outline, const fs::path& out, std::size_t variant,
                                  std::vector<RunResult>& results, double wall_seconds) {
  std::sort(results.begin(), results.end(), [](const RunResult& a, const RunResult& b) { return a.index < b.index; });
  const fs::path dir = outline.variant_dir(out, variant);
  io::write_file_atomic(dir / "summary.json",
                        summary_json(results, outline.config_given, outline.config_used, wall_seconds).dump(2) + "\n");
  const std::string table = table_markdown(results, outline.title(variant));
  io::write_file_atomic(dir / "table.md", table);
  io::write_file_atomic(dir / "table.csv", table_csv(results));
  for (RunResult& r : results) {
    const fs::path csv = dir / r.id / "trajectory.csv";
    if (r.trajectory.empty() && fs::exists(csv)) r.trajectory = read_trajectory_csv(csv);
  }
  io::write_bgr(dir / "trajectories.png", plot_scenario(results));
  html::write_results_report(dir);  // last: from the files above and the runs' own
  return table;
}

std::string write_sweep_reports(const fs::path& out, const std::vector<VariantResult>& variants) {
  const std::string csv = sweep_csv(variants);
  io::write_file_atomic(out / "sweep.csv", csv);
  for (const auto& [name, picture] : sweep_plots(variants)) io::write_bgr(out / name, picture);
  html::write_results_report(out);
  return csv;
}

}  // namespace lavender::sim
