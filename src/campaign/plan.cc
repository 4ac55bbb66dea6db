#include "lavender/campaign/plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "lavender/common/error.h"
#include "lavender/config/search_path.h"
#include "lavender/campaign/shard.h"
#include "lavender/field/generator.h"
#include "lavender/field/spec.h"
#include "lavender/mission/route.h"
#include "lavender/field/catalogue.h"
#include "lavender/physics/urdf_model.h"
#include "lavender/sim/provenance.h"
#include "lavender/sim/world.h"

namespace lavender::campaign {

using sim::InputHasher;
using sim::LoadedInputs;
using sim::OutlineVariant;
using sim::PlanOutline;
using sim::RunEntry;
using sim::RunPlan;
using sim::ScenarioParams;
using sim::SweepParams;
using sim::world_spec_key;
namespace {

std::string format_number(double x, bool integer) {
  char buf[32];
  if (integer) {
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(std::llround(x)));
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", x);
  }
  return buf;
}

// The swept keys' values for every variant.
std::vector<KeyValues> sweep_variants(const SweepParams& sweep) {
  if (sweep.keys.empty()) return {KeyValues{}};
  std::vector<KeyValues> out;
  if (sweep.mode == "grid") {
    out.push_back({});
    for (const auto& k : sweep.keys) {
      std::vector<KeyValues> next;
      for (const auto& partial : out) {
        for (const auto& value : k.values) {
          KeyValues v = partial;
          v.emplace_back(k.key, value);
          next.push_back(std::move(v));
        }
      }
      out = std::move(next);
    }
    return out;
  }
  // Random: `samples` draws of the keys with a range; keys that list values
  // are crossed with every draw (e.g. each controller mode on the same rows).
  Rng rng = Rng(sweep.seed).stream("sweep");
  for (int i = 0; i < sweep.samples; ++i) {
    std::vector<KeyValues> draw{{}};
    for (const auto& k : sweep.keys) {
      if (k.values.empty()) {
        const std::string value = format_number(rng.uniform(k.min, k.max), k.integer);
        for (auto& partial : draw) partial.emplace_back(k.key, value);
        continue;
      }
      std::vector<KeyValues> crossed;
      for (const auto& partial : draw) {
        for (const auto& value : k.values) {
          crossed.push_back(partial);
          crossed.back().emplace_back(k.key, value);
        }
      }
      draw = std::move(crossed);
    }
    out.insert(out.end(), draw.begin(), draw.end());
  }
  return out;
}

// `world.rows.pitch_m=1.4` is a change to the world spec, not to the
// scenario's `world` block: it is appended to world.set, so that every
// world key can be set and swept like any scenario key.
void apply_scenario_override(config::Document& doc, const std::string& assignment, const std::string& origin) {
  static const std::vector<std::string> kWorldRefKeys{"file", "seed", "seed_per_run", "set"};
  if (assignment.rfind("world.", 0) == 0) {
    const std::string rest = assignment.substr(6);
    const std::string first = rest.substr(0, rest.find_first_of(".="));
    if (std::find(kWorldRefKeys.begin(), kWorldRefKeys.end(), first) == kWorldRefKeys.end()) {
      YAML::Node world = doc.root["world"];
      if (!world.IsDefined() || world.IsNull()) {
        doc.root["world"] = YAML::Node(YAML::NodeType::Map);
        world.reset(doc.root["world"]);
      }
      if (!world.IsMap()) throw InputError(origin + " " + assignment + ": world is not a map of keys");
      YAML::Node set = world["set"];
      if (!set.IsDefined() || set.IsNull()) {
        world["set"] = YAML::Node(YAML::NodeType::Sequence);
        set.reset(world["set"]);
      }
      // Its origin by its place in the list, for the world's messages.
      doc.overridden["world.set[" + std::to_string(set.size()) + "]"] = origin + " " + assignment;
      set.push_back(rest);
      return;
    }
  }
  config::apply_override(doc, assignment, origin);
}

// The folder a key's relative path is looked up from: the working folder for
// a value given with --set, else the scenario file's own folder.
std::filesystem::path base_folder(const config::Document& doc, const std::string& key,
                                  const std::filesystem::path& scenario_dir) {
  return doc.origin_of(key) == "--set" ? std::filesystem::path(".") : scenario_dir;
}

// Finds the files a run reads (config/search_path.h) and puts the paths found
// into its parameters; config_used keeps them as written.
void find_run_files(ScenarioParams& p, const config::Document& doc, const std::filesystem::path& scenario_dir) {
  auto find = [&](std::string& value, const std::string& key, const std::string& what) {
    value = config::find_path(value, base_folder(doc, key, scenario_dir), doc.origin_of(key) + ": " + key, what).string();
  };
  find(p.world.file, "world.file", "world file");
  find(p.robot.urdf, "robot.urdf", "URDF file");
  if (p.controller.mode == "external") {
    external::find_command(*p.controller.external, doc.origin_of("controller.external.command") + ": controller.external.command",
                 base_folder(doc, "controller.external.command", scenario_dir), scenario_dir);
  }
  if (p.perception.segmenter == "external") {
    external::find_command(*p.perception.external, doc.origin_of("perception.external.command") + ": perception.external.command",
                 base_folder(doc, "perception.external.command", scenario_dir), scenario_dir);
  }
  if (p.perception.segmenter == "nn") {
    if (p.perception.model.empty()) p.perception.model = perception::kShippedModel;
    find(p.perception.model, "perception.model", "model file");
  }
  if (p.perception.segmenter == "torchscript") {
    find(p.perception.torchscript->model, "perception.torchscript.model", "TorchScript model file");
  }
}


// The segmenters a closed-loop run can feed: it renders its frames, so it has
// no recorded masks (`mask` is for lavender replay).
const std::vector<std::string> kRunSegmenters{"oracle", "colour", "nn", "torchscript", "external"};

// What only the files can tell, each file read once: that the world loads and
// has the corridor, and that the URDF is a robot the physics can drive.
struct FileChecks {
  std::map<std::string, std::vector<std::filesystem::path>> urdfs;  // loaded and found good: their mesh files
  std::map<std::string, field::Field> layouts; // by world file and overrides
  std::map<std::string, std::vector<field::ModelInput>> plant_files;  // by world spec: catalogues, then what their models read
  std::map<std::vector<std::string>, std::vector<field::ModelInput>> catalogues;  // the same, by catalogue files
  InputHasher hasher;
  std::shared_ptr<LoadedInputs> loaded = std::make_shared<LoadedInputs>();  // kept for the runs
};

// Where each of world.set's overrides was written: a --set, a sweep, a run
// list's entry or the scenario's own world.set.
std::vector<std::string> world_set_origins(const config::Document& doc, std::size_t count) {
  std::vector<std::string> origins;
  for (std::size_t i = 0; i < count; ++i) {
    const std::string at = "world.set[" + std::to_string(i) + "]";
    const auto it = doc.overridden.find(at);
    origins.push_back(it != doc.overridden.end() ? it->second : doc.origin_of("world.set") + ": " + at);
  }
  return origins;
}

// The world's layout (its geometry: the same for every seed), loaded once
// for each world file and overrides.
const field::Field& layout_of(const ScenarioParams& p, const config::Document& doc, FileChecks& checks) {
  const std::string key = world_spec_key(p.world);
  auto it = checks.layouts.find(key);
  if (it == checks.layouts.end()) {
    const field::WorldSpec spec =
        field::load_world(p.world.file, p.world.set, world_set_origins(doc, p.world.set.size()));
    it = checks.layouts.emplace(key, field::generate_layout(spec)).first;
    checks.loaded->world_specs.emplace(key, spec);
  }
  return it->second;
}

// The run's corridor exists, and its start lies before the corridor's end
// (a start at or past it would "reach the end" without driving).
void check_world(const ScenarioParams& p, const config::Document& doc, const RunPlan& run, const std::string& file,
                 FileChecks& checks) {
  const field::Field& layout = layout_of(p, doc, checks);
  const int count = static_cast<int>(layout.corridors.size());
  if (run.corridor < 0 || run.corridor >= count) {
    throw InputError(file + ": corridors: " + run.id + " drives corridor " + std::to_string(run.corridor) + " but " +
                     p.world.file + " has " + std::to_string(count) + " (0 to " + std::to_string(count - 1) + ")");
  }
  const double length = layout.corridors[run.corridor].centerline.length();
  if (!p.coverage && p.start.s_m >= length) {
    char rule[160];
    std::snprintf(rule, sizeof rule, "must be before the end of corridor %d (%.3f m along it), or the run drives nothing",
                  run.corridor, length);
    throw InputError(doc.origin_of("start.s_m") + ": start.s_m: " + rule + ", got " + config::describe(p.start.s_m));
  }
}

// A coverage route planned on the world's layout, so that a turn that does
// not fit stops the plan. Returns the route's first corridor.
int check_route(const ScenarioParams& p, const config::Document& doc, const std::string& file, FileChecks& checks) {
  return mission::plan_route(layout_of(p, doc, checks), *p.coverage, file).legs.front().corridor;
}

// The URDF parsed into the robot model (values and meshes checked there), so a
// bad robot stops the plan instead of failing every run.
// `origin` names where the key was set: the file, `--set`, or a run's set list.
void check_robot(const ScenarioParams& p, const std::string& origin, FileChecks& checks) {
  auto& urdfs = checks.urdfs;
  if (urdfs.count(p.robot.urdf) != 0) return;
  physics::RobotModel robot;
  try {
    robot = physics::load_urdf(p.robot.urdf);
  } catch (const InputError& e) {
    throw InputError(origin + ": robot.urdf: " + e.what());
  }
  std::set<std::filesystem::path> meshes;
  for (const physics::Link& link : robot.links) {
    for (const physics::Shape& s : link.collisions) {
      if (s.kind == physics::ShapeKind::kMesh) meshes.insert(s.mesh_file);
    }
    for (const physics::Visual& v : link.visuals) {
      if (v.shape.kind == physics::ShapeKind::kMesh) meshes.insert(v.shape.mesh_file);
    }
  }
  urdfs[p.robot.urdf].assign(meshes.begin(), meshes.end());
  checks.loaded->robots.emplace(p.robot.urdf, std::move(robot));
}

// The catalogues a world's fields are made from, checked against the world
// for each world file and overrides, and their models (every mesh, material
// and image loads) once for each set of catalogue files: a sweep of 40
// worlds of one catalogue loads its meshes once, not 40 times.
void check_plants(const ScenarioParams& p, const config::Document& doc, FileChecks& checks) {
  const std::string key = world_spec_key(p.world);
  if (checks.plant_files.count(key) != 0) return;
  layout_of(p, doc, checks);  // the spec, read once
  const field::ModelCatalog catalogue = field::catalogue_for_world(checks.loaded->world_specs.at(key), p.world.file);
  auto it = checks.catalogues.find(catalogue.files);
  if (it == checks.catalogues.end()) {
    field::check_catalogue_meshes(catalogue);
    it = checks.catalogues.emplace(catalogue.files, field::catalogue_inputs(catalogue)).first;
  }
  checks.plant_files.emplace(key, it->second);
}

// Every file the run reads, hashed (provenance.h).
nlohmann::json inputs_of(const ScenarioParams& p, const nlohmann::json& scenario, FileChecks& checks) {
  InputHasher& h = checks.hasher;
  nlohmann::json list = nlohmann::json::array();
  list.push_back(scenario);
  list.push_back(h.entry("world", p.world.file));
  list.push_back(h.entry("urdf", p.robot.urdf));
  for (const auto& mesh : checks.urdfs.at(p.robot.urdf)) list.push_back(h.entry("robot mesh", mesh));
  for (const auto& [role, file] : checks.plant_files.at(world_spec_key(p.world))) list.push_back(h.entry(role, file));
  if (p.perception.segmenter == "nn") list.push_back(h.entry("model weights", p.perception.model));
  if (p.perception.segmenter == "torchscript") list.push_back(h.entry("torchscript model", p.perception.torchscript->model));
  return list;
}

void check_segmenter(const ScenarioParams& p, const std::string& origin) {
  const std::string& s = p.perception.segmenter;
  if (std::find(kRunSegmenters.begin(), kRunSegmenters.end(), s) != kRunSegmenters.end()) return;
  std::string allowed;
  for (const auto& k : kRunSegmenters) allowed += (allowed.empty() ? "" : ", ") + k;
  throw InputError(origin + ": perception.segmenter: must be one of " + allowed + " for lavender run, got " + s +
                   (s == "mask" ? " (recorded masks exist only for lavender replay)" : ""));
}

void check_files(const config::Document& doc, const RunPlan& run, const std::string& file, FileChecks& checks) {
  check_segmenter(run.params, doc.origin_of("perception.segmenter"));
  check_world(run.params, doc, run, file, checks);
  check_plants(run.params, doc, checks);
  check_robot(run.params, doc.origin_of("robot.urdf"), checks);
}

// Where a scenario came from.
struct ScenarioSource {
  std::string label;             // for messages: the file, or the text's name
  std::string stem;              // the plan's name when the scenario has none
  std::filesystem::path folder;  // relative paths in it start here
  std::filesystem::path file;    // the file; empty for text
  std::string text;              // hashed for provenance when there is no file
};

Plan plan_from(config::Document base, const ScenarioSource& source, const std::vector<std::string>& cli_sets);

}  // namespace

std::size_t Plan::run_count() const {
  std::size_t n = 0;
  for (const auto& v : variants) n += v.runs.size();
  return n;
}

Plan make_plan(const std::filesystem::path& scenario_file, const std::vector<std::string>& cli_sets) {
  return plan_from(config::load_file(scenario_file, "scenario file"),
                   {scenario_file.string(), scenario_file.stem().string(), config::folder_of(scenario_file), scenario_file, ""},
                   cli_sets);
}

Plan make_plan_from_text(const std::string& text, const std::string& name, const std::filesystem::path& folder,
                         const std::vector<std::string>& cli_sets) {
  return plan_from(config::from_string(text, name), {name, std::filesystem::path(name).stem().string(), folder, {}, text},
                   cli_sets);
}

Plan make_plan_from_document(const config::Document& document, const std::filesystem::path& folder,
                             const std::vector<std::string>& cli_sets) {
  config::Document copy = document;  // a deep copy: overrides must not write through to the caller's
  copy.root.reset(YAML::Clone(document.root));
  YAML::Emitter text;
  text << document.root;
  return plan_from(std::move(copy),
                   {document.source, std::filesystem::path(document.source).stem().string(), folder, {}, text.c_str()},
                   cli_sets);
}

namespace {

Plan plan_from(config::Document base, const ScenarioSource& source, const std::vector<std::string>& cli_sets) {
  for (const auto& set : cli_sets) apply_scenario_override(base, set, "--set");
  const auto scenario = config::read_document<ScenarioParams>(base);
  const std::string& file = source.label;

  Plan plan;
  plan.file = source.file;
  plan.name = scenario.name.empty() ? source.stem : scenario.name;
  plan.config_given = config::yaml_to_json(base.root);
  plan.config_used = config::to_json(scenario);
  for (const auto& k : scenario.sweep.keys) plan.sweep_keys.push_back(k.key);

  // The run list: explicit, or `count` runs from `seed`.
  std::vector<RunEntry> entries = scenario.runs.list;
  if (entries.empty()) {
    for (int i = 0; i < scenario.runs.count; ++i) entries.push_back({scenario.runs.seed + static_cast<std::uint64_t>(i), "", -1, {}});
  }

  FileChecks checks;
  const nlohmann::json scenario_input = source.file.empty() ? checks.hasher.text_entry("scenario", source.label, source.text)
                                                            : checks.hasher.entry("scenario", source.file);
  const auto variants = sweep_variants(scenario.sweep);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    Variant variant;
    variant.values = variants[v];
    if (!scenario.sweep.keys.empty()) {
      char id[32];
      std::snprintf(id, sizeof id, "variant_%03zu", v);
      variant.id = id;
    }
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const RunEntry& e = entries[i];
      // A deep copy: YAML::Node's operator= would write through to `base`.
      config::Document doc;
      doc.source = base.source;
      doc.overridden = base.overridden;
      doc.root.reset(YAML::Clone(base.root));
      for (const auto& [key, value] : variant.values) {
        apply_scenario_override(doc, key + "=" + value, file + ": sweep (" + variant.id + ")");
      }
      for (const auto& s : e.set) {
        apply_scenario_override(doc, s, file + ": runs.list[" + std::to_string(i) + "].set");
      }
      RunPlan run;
      run.params = config::read_document<ScenarioParams>(doc);
      run.index = static_cast<int>(i);
      run.seed = e.seed;
      run.id = sim::run_id(run.index, run.seed);
      run.type = !e.type.empty() ? e.type : run.params.runs.type;
      run.corridor = e.corridor >= 0 ? e.corridor
                                     : run.params.corridors[i % run.params.corridors.size()];
      run.config_used = config::to_json(run.params);
      find_run_files(run.params, doc, source.folder);
      // A coverage run starts in its route's first corridor.
      if (run.params.coverage) run.corridor = check_route(run.params, doc, file, checks);
      run.config_used["run"] = {{"seed", run.seed}, {"corridor", run.corridor}, {"type", run.type}, {"id", run.id}};
      check_files(doc, run, file, checks);
      run.inputs = inputs_of(run.params, scenario_input, checks);
      variant.runs.push_back(std::move(run));
    }
    plan.variants.push_back(std::move(variant));
  }
  plan.loaded = std::move(checks.loaded);
  return plan;
}

}  // namespace

void require_external_allowed(const Plan& plan, bool allowed) {
  if (external::allowed(allowed)) return;
  for (const Variant& v : plan.variants) {
    for (const RunPlan& r : v.runs) {
      const auto refuse = [&](const std::string& key, const std::vector<std::string>& command) {
        throw InputError((plan.file.empty() ? plan.name : plan.file.string()) + ": " + key + ": the scenario starts the program " +
                         config::describe(command) + "; " + external::kNotAllowed);
      };
      if (r.params.controller.mode == "external") {
        refuse("controller.external.command", r.config_used["controller"]["external"]["command"].get<std::vector<std::string>>());
      }
      if (r.params.perception.segmenter == "external") {
        refuse("perception.external.command", r.config_used["perception"]["external"]["command"].get<std::vector<std::string>>());
      }
    }
  }
}

PlanOutline outline_of(const Plan& plan) {
  PlanOutline o{plan.name, plan.config_given, plan.config_used, plan.sweep_keys, {}};
  for (const Variant& v : plan.variants) {
    OutlineVariant& ov = o.variants.emplace_back(OutlineVariant{v.id, v.values, {}});
    for (const RunPlan& r : v.runs) ov.runs.push_back({r.id, r.seed});
  }
  return o;
}

std::string plan_hash(const Plan& plan) {
  nlohmann::json runs = nlohmann::json::array();
  for (const Variant& v : plan.variants) {
    for (const RunPlan& r : v.runs) runs.push_back({{"variant", v.id}, {"id", r.id}, {"config_used", r.config_used}});
  }
  return fingerprint(nlohmann::json{{"name", plan.name}, {"runs", runs}}.dump());
}

}  // namespace lavender::campaign
