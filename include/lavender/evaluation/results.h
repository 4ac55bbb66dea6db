// Results as `regress`, `compare` and the JUnit writer read them back from
// disk: a batch (a folder with summary.json, or a summary.json, or a
// table.csv) or a sweep (a folder with sweep.csv and one folder per variant,
// each with its summary.json). Fields that newer programs add (plants
// damaged, a supervisor's interventions) are read where present and left
// empty where absent, so that older results still compare.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace lavender::evaluation {

// One corridor of a coverage run, from the run's result.json or, failing
// that, the corridor table in table.md (3 decimals for metres, 1 for degrees).
struct CorridorRow {
  int leg = 0;                                    // position in the route
  int corridor = 0;
  bool success = false;                           // completed
  std::string reason;
  std::optional<double> rmse_m;                   // none: nothing of it driven
  std::optional<double> entry_lateral_m;          // none: not reached, or the first leg
  std::optional<double> entry_heading_deg;
  std::optional<int> plants_damaged;
};

// One run of a batch, from summary.json's per_run (or table.csv's row).
struct RunRow {
  int test = 0;                                   // index + 1
  std::string id;                                 // "run_00_seed_1"; "" in an old table.csv without ids
  std::optional<std::uint64_t> seed;
  std::optional<int> corridor;
  std::optional<double> rmse_m;                   // none: nothing of the row driven
  std::optional<double> path_m;
  double wall_seconds = 0;
  bool success = false;
  std::string reason;                             // outcome name, or "error: ..."
  std::optional<int> plants_damaged;              // absent in older results
  std::optional<int> interventions;               // runs with a supervisor only
  std::optional<double> autonomous_distance_m, metres_per_intervention, time_lost_s;
  std::optional<std::vector<CorridorRow>> corridors;  // coverage runs whose corridors could be read
  bool error() const { return reason.rfind("error", 0) == 0; }  // the run could not be carried out
  std::string name() const;                       // "test 2 (run_01_seed_2)"
};

// One batch: a plain results folder, or one variant of a sweep.
struct Batch {
  std::filesystem::path file;                     // the summary.json or table.csv read
  std::string variant;                            // "" for a plain batch, else its folder ("variant_003")
  std::vector<std::pair<std::string, std::string>> values;  // a variant's swept keys and values (sweep.csv)
  std::optional<nlohmann::json> config_used;      // summary.json's; none from a table.csv
  std::string name;                               // the scenario's name (config_used.name), "" if unknown
  std::vector<RunRow> runs;                       // in file order
  std::optional<double> rmse_mean_m;
  int successes = 0, count = 0;
  double success_rate = 0;
  // "variant_003 (controller.mode=robust)", or "" for a plain batch; just
  // "variant_003" when the values would make it longer than 60 characters
  // (a random sweep's draws: sweep.csv has them).
  std::string label() const;
};

struct Results {
  std::filesystem::path path;                     // as given
  bool sweep = false;
  std::vector<Batch> variants;                    // one for a plain batch
};

// Reads a results folder (a batch's or a sweep's), a summary.json or a
// table.csv. Throws InputError naming the file and what is wrong.
Results load_results(const std::filesystem::path& path);

// A difference between two configurations, at a key path ("controller.mode"),
// with each side's value as JSON text ("(absent)" where a side lacks it).
struct Difference {
  std::string key, baseline, current;
  bool one_side = false;  // only one side records the key (a setting added to the program since the other was made)
};

// The differences one a line, "<indent>key: baseline -> current"; keys that
// one side alone records are summed up on one line per top-level key
// ("controller (24 keys)"), since they tell of the program, not of the runs.
std::string differences_text(const std::vector<Difference>& differences, const std::string& indent);

// The settings part of a report: "settings: the same\n", or "settings that
// differ (<what>):\n" and differences_text; with one-sided keys only, "settings:
// the same where both record them" and that line.
std::string settings_text(const std::vector<Difference>& differences, const std::string& what);

// What makes two batches the same test cases: the scenario's name, its
// world, corridors, runs and start blocks and a coverage mission's count,
// first corridor, pattern and corridors (config_used, with a sweep
// variant's values applied), and each run's id and seed, in order. A key
// that only one side has (a setting a newer program added) is not a
// difference of test cases. Empty when they are the same test cases. A side
// without a configuration (a table.csv) is compared by its runs' ids and
// seeds only.
std::vector<Difference> test_case_differences(const Batch& baseline, const Batch& current);

// Every other setting of config_used that differs (the controller under
// test, the segmenter...), leaf by leaf. Timing, provenance and the
// software's version are not settings and never appear here.
std::vector<Difference> setting_differences(const Batch& baseline, const Batch& current);

}  // namespace lavender::evaluation
