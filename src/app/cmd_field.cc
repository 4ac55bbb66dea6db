// lavender field WORLD --out DIR: generates a field and writes its ground
// truth (field.json) and a top view (field.png) for people to check.
#include <cstdio>
#include <iostream>

#include "args.h"
#include "commands.h"
#include "output.h"
#include "lavender/common/error.h"
#include "lavender/config/search_path.h"
#include "lavender/config/visit.h"
#include "lavender/field/field_io.h"
#include "lavender/field/generator.h"
#include "lavender/field/catalogue.h"
#include "lavender/field/summary.h"
#include "lavender/field/top_view.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"

namespace lavender::app {
namespace {

std::uint64_t parse_seed(const std::string& text) {
  std::size_t used = 0;
  try {
    if (!text.empty() && text[0] != '-') {
      const unsigned long long x = std::stoull(text, &used);
      if (used == text.size()) return x;
    }
  } catch (const std::exception&) {
  }
  throw InputError("--seed: must be a non-negative integer, got " + text);
}

}  // namespace

int cmd_field(const Argv& argv) {
  ArgParser parser("field", "Generate a field from a world spec; write field.json (ground truth) and field.png (top view).");
  parser.positional("WORLD", "world spec, e.g. worlds/tuscania_a.yaml, or a shipped world by its name (tuscania_a)")
      .option("--out", "DIR", "folder for field.json and field.png (required)")
      .option("--seed", "N", "generator seed (default 1)")
      .option("--assets", "DIR", "assets folder with the shipped catalogue plants/models.yaml (default: beside WORLD or its folder, else on the search path)")
      .repeated("--set", "KEY=VALUE", "override a key of the world spec, e.g. rows.count=3 (no 'world.' before it)")
      .flag(io::kReplaceFlag, kReplaceHelp)
      .exit_statuses("field.json and field.png are written");
  const auto args = parser.parse(argv);
  if (!args) return kExitOk;
  const std::filesystem::path world = config::find_named_cli_path(args->positional()[0], "worlds", "WORLD", "world");
  const auto out = args->value("--out");
  if (!out) throw InputError("lavender field: --out DIR is required");
  const std::uint64_t seed = parse_seed(args->value_or("--seed", "1"));
  const std::filesystem::path assets = args->value("--assets") ? std::filesystem::path(*args->value("--assets")) : field::assets_folder_for(world);

  // Everything is validated before anything is written.
  const std::filesystem::path dir = *out;
  const io::OutputRule rule = output_rule(*args, "--out " + dir.string());
  io::check_output_folder(dir, rule);
  const field::WorldSpec spec = field::load_world(world, world_spec_sets(args->values("--set"), "field"));
  const field::ModelCatalog catalog = field::catalogue_for_world(spec, world, assets);
  field::check_catalogue_meshes(catalog);
  const field::Field f = field::generate_field(spec, seed, catalog);

  const io::OutputFolder folder(dir, rule);
  io::write_file_atomic(dir / "field.json", field::field_json_text(f, assets, config::to_json(spec)));
  io::write_bgr(dir / "field.png", field::draw_top_view(f));

  const field::FieldSummary s = field::summarize(f);
  std::printf("%s (seed %llu): %d rows x %.2f m, pitch %.2f m, %d plants (spacing %.3f m, %.1f %% missing), %d weeds\n",
              f.name.c_str(), static_cast<unsigned long long>(seed), s.rows, s.row_length_m, f.row_pitch_m, s.plants,
              s.mean_plant_spacing_m, 100 * s.missing_plant_share, s.weeds);
  std::printf("free corridor width: %.3f m mean, %.3f m narrowest (canopy %.2f m, height %.2f m)\n", s.mean_free_width_m,
              s.narrowest_free_width_m, s.mean_canopy_diameter_m, s.mean_plant_height_m);
  std::printf("wrote %s and %s\n", (dir / "field.json").c_str(), (dir / "field.png").c_str());
  return kExitOk;
}

}  // namespace lavender::app
