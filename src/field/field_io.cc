#include "lavender/field/field_io.h"

#include <cmath>

#include "lavender/common/error.h"
#include "lavender/field/summary.h"
#include "lavender/io/files.h"

namespace lavender::field {
namespace {

constexpr const char* kFormat = "lavender.field/1";
// The terrain's heights are written to 0.1 mm (the ground's bumps are
// centimetres), one grid row a line: a planner reads them as a 2-D array.
constexpr double kHeightStepM = 1e-4;
constexpr const char* kHeightsPlaceholder = "@terrain.heights_m@";

// Rounds every float in place to 1e-6: short lines, and no digits that only
// say how a value was computed.
void round_floats(nlohmann::json& j) {
  if (j.is_number_float()) {
    j = std::round(j.get<double>() * 1e6) / 1e6 + 0.0;  // + 0.0 turns -0 into 0
  } else if (j.is_structured()) {
    for (auto& child : j) round_floats(child);
  }
}

nlohmann::json xy(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

nlohmann::json polyline(const geometry::Polyline2& line) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : line.points()) out.push_back(xy(p));
  return out;
}

const char* kind_name(InstanceKind k) { return k == InstanceKind::kWeed ? "weed" : "lavender"; }

nlohmann::json instance(const Instance& p, const Field& f) {
  return {{"model", p.model},
          {"mesh", f.models[static_cast<std::size_t>(p.model)].name},
          {"position", {p.position.x(), p.position.y(), p.position.z()}},
          {"yaw_rad", p.yaw_rad},
          {"scale", p.scale},
          {"height_m", p.height_m},
          {"canopy_radius_m", p.canopy_radius_m},
          {"core_radius_m", p.core_radius_m},
          {"core_height_m", p.core_height_m},
          {"tint", {p.tint.x(), p.tint.y(), p.tint.z()}},
          {"row", p.row},
          {"blocking", p.blocking}};
}

Eigen::Vector2d read_xy(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

geometry::Polyline2 read_polyline(const nlohmann::json& j) {
  std::vector<Eigen::Vector2d> points;
  for (const auto& p : j) points.push_back(read_xy(p));
  return geometry::Polyline2(std::move(points));
}

Instance read_instance(const nlohmann::json& j, InstanceKind kind) {
  Instance p;
  p.kind = kind;
  p.model = j.at("model").get<int>();
  const auto& pos = j.at("position");
  p.position = {pos.at(0).get<double>(), pos.at(1).get<double>(), pos.at(2).get<double>()};
  p.yaw_rad = j.at("yaw_rad").get<double>();
  p.scale = j.at("scale").get<double>();
  p.height_m = j.at("height_m").get<double>();
  p.canopy_radius_m = j.at("canopy_radius_m").get<double>();
  p.core_radius_m = j.at("core_radius_m").get<double>();
  p.core_height_m = j.value("core_height_m", 0.0);
  const auto& t = j.at("tint");
  p.tint = {t.at(0).get<float>(), t.at(1).get<float>(), t.at(2).get<float>()};
  p.row = j.at("row").get<int>();
  p.blocking = j.at("blocking").get<bool>();
  return p;
}

// The grid of terrain.heights_m: ny rows of nx heights each.
// The terrain's heights as ny rows of nx, rounded to kHeightStepM.
nlohmann::json heights_json(const Terrain& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (int iy = 0; iy < t.ny; ++iy) {
    nlohmann::json row = nlohmann::json::array();
    for (int ix = 0; ix < t.nx; ++ix) {
      const double h = t.height_m[static_cast<std::size_t>(iy) * static_cast<std::size_t>(t.nx) + static_cast<std::size_t>(ix)];
      row.push_back(std::round(h / kHeightStepM) * kHeightStepM + 0.0);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void read_heights(const nlohmann::json& rows, Terrain& t) {
  if (t.nx < 0 || t.ny < 0 || !rows.is_array() || rows.size() != static_cast<std::size_t>(t.ny)) {
    throw std::invalid_argument("terrain.heights_m: must be ny (" + std::to_string(t.ny) + ") rows");
  }
  t.height_m.reserve(static_cast<std::size_t>(t.nx) * static_cast<std::size_t>(t.ny));
  for (const auto& row : rows) {
    if (!row.is_array() || row.size() != static_cast<std::size_t>(t.nx)) {
      throw std::invalid_argument("terrain.heights_m: every row must hold nx (" + std::to_string(t.nx) + ") heights");
    }
    for (const auto& h : row) t.height_m.push_back(h.get<float>());
  }
}

// A model's file as field.json names it: relative to the assets folder, so
// that the shipped models' names are the same on every machine; absolute
// where no relative path leads there; "" for a level made at load time.
std::string path_name(const std::filesystem::path& file, const std::filesystem::path& assets_dir) {
  if (file.empty()) return "";
  const std::filesystem::path relative = file.lexically_relative(assets_dir);
  if (!relative.empty() && file.is_absolute() == assets_dir.is_absolute()) return relative.generic_string();
  return std::filesystem::absolute(file).lexically_normal().generic_string();
}

std::filesystem::path read_path(const nlohmann::json& name, const std::filesystem::path& assets_dir) {
  const std::string text = name.get<std::string>();
  return text.empty() ? std::filesystem::path() : assets_dir / text;
}

nlohmann::json model_json(const Model& m, const std::filesystem::path& assets_dir) {
  nlohmann::json lods = nlohmann::json::array();
  for (const auto& l : m.lods) lods.push_back(path_name(l, assets_dir));
  const Eigen::Vector3f& o = m.load.offset;
  return {{"name", m.name},
          {"kind", kind_name(m.kind)},
          {"group", m.group},
          {"catalogue", path_name(m.catalogue, assets_dir)},
          {"lods", lods},
          {"scale", m.load.scale},
          {"up", m.load.up == mesh::UpAxis::kY ? "y" : "z"},
          {"offset", {o.x(), o.y(), o.z()}},
          {"height_m", m.height_m},
          {"canopy_radius_m", m.canopy_radius_m},
          {"core_radius_m", m.core_radius_m},
          {"core_height_m", m.core_height_m}};
}

Model read_model(const nlohmann::json& m, const std::filesystem::path& assets_dir) {
  Model model;
  model.name = m.at("name").get<std::string>();
  model.kind = m.at("kind").get<std::string>() == "weed" ? InstanceKind::kWeed : InstanceKind::kLavender;
  model.group = m.value("group", "");
  if (m.contains("catalogue")) model.catalogue = read_path(m.at("catalogue"), assets_dir);
  for (std::size_t l = 0; l < 3; ++l) model.lods[l] = read_path(m.at("lods").at(l), assets_dir);
  model.load.scale = m.value("scale", 1.0f);
  model.load.up = m.value("up", "z") == "y" ? mesh::UpAxis::kY : mesh::UpAxis::kZ;
  if (m.contains("offset")) {
    const auto& o = m.at("offset");
    model.load.offset = {o.at(0).get<float>(), o.at(1).get<float>(), o.at(2).get<float>()};
  }
  model.height_m = m.at("height_m").get<double>();
  model.canopy_radius_m = m.at("canopy_radius_m").get<double>();
  model.core_radius_m = m.at("core_radius_m").get<double>();
  model.core_height_m = m.value("core_height_m", 0.0);
  return model;
}

}  // namespace

nlohmann::json field_to_json(const Field& f, const std::filesystem::path& assets_dir, const nlohmann::json& world) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["name"] = f.name;
  j["seed"] = f.seed;
  j["row_pitch_m"] = f.row_pitch_m;
  j["row_length_m"] = f.row_length_m;
  j["headland_m"] = f.headland_m;
  if (!world.is_null()) j["world"] = world;
  j["summary"] = to_json(summarize(f));
  const auto [lo, hi] = std::minmax_element(f.terrain.height_m.begin(), f.terrain.height_m.end());
  j["terrain"] = {{"origin_x_m", f.terrain.origin_x_m}, {"origin_y_m", f.terrain.origin_y_m},
                  {"cell_m", f.terrain.cell_m},         {"nx", f.terrain.nx},
                  {"ny", f.terrain.ny},
                  {"min_height_m", f.terrain.height_m.empty() ? 0.0 : static_cast<double>(*lo)},
                  {"max_height_m", f.terrain.height_m.empty() ? 0.0 : static_cast<double>(*hi)},
                  {"heights_m", heights_json(f.terrain)}};
  for (const auto& m : f.models) j["models"].push_back(model_json(m, assets_dir));
  for (const auto& r : f.rows) {
    j["rows"].push_back({{"index", r.index},
                         {"start", xy(r.line.points().front())},
                         {"end", xy(r.line.points().back())},
                         {"line", polyline(r.line)}});
  }
  j["corridors"] = nlohmann::json::array();
  for (const auto& c : f.corridors) {
    j["corridors"].push_back({{"index", c.index},
                              {"left_row", c.left_row},
                              {"right_row", c.right_row},
                              {"free_width_m", c.free_width_m},
                              {"narrowest_free_width_m", c.narrowest_free_width_m},
                              {"start", xy(c.centerline.points().front())},
                              {"end", xy(c.centerline.points().back())},
                              {"centerline", polyline(c.centerline)}});
  }
  j["plants"] = nlohmann::json::array();
  for (const auto& p : f.plants) j["plants"].push_back(instance(p, f));
  j["weeds"] = nlohmann::json::array();
  for (const auto& w : f.weeds) j["weeds"].push_back(instance(w, f));
  round_floats(j);
  return j;
}

std::string field_json_text(const Field& f, const std::filesystem::path& assets_dir, const nlohmann::json& world) {
  // An indented dump puts every number on a line of its own: the heights'
  // grid goes in compact, a row a line, where a placeholder held its place.
  nlohmann::json j = field_to_json(f, assets_dir, world);
  nlohmann::json& heights = j.at("terrain").at("heights_m");
  std::string grid = "[";
  for (std::size_t iy = 0; iy < heights.size(); ++iy) grid += (iy == 0 ? "\n   " : ",\n   ") + heights[iy].dump();
  grid += heights.empty() ? "]" : "\n  ]";
  heights = kHeightsPlaceholder;
  std::string text = j.dump(1) + "\n";
  const std::string placeholder = std::string("\"") + kHeightsPlaceholder + "\"";
  text.replace(text.find(placeholder), placeholder.size(), grid);
  return text;
}

Field read_field_json(const std::filesystem::path& file, const std::filesystem::path& assets_dir) {
  const std::string text = io::read_file(file);
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.value("format", "") != kFormat) throw InputError(file.string() + ": format: must be " + kFormat);
    Field f;
    f.name = j.at("name").get<std::string>();
    f.seed = j.at("seed").get<std::uint64_t>();
    f.row_pitch_m = j.at("row_pitch_m").get<double>();
    f.row_length_m = j.at("row_length_m").get<double>();
    f.headland_m = j.at("headland_m").get<double>();
    const auto& t = j.at("terrain");
    f.terrain.origin_x_m = t.at("origin_x_m").get<double>();
    f.terrain.origin_y_m = t.at("origin_y_m").get<double>();
    f.terrain.cell_m = t.at("cell_m").get<double>();
    f.terrain.nx = t.at("nx").get<int>();
    f.terrain.ny = t.at("ny").get<int>();
    read_heights(t.at("heights_m"), f.terrain);
    for (const auto& m : j.at("models")) f.models.push_back(read_model(m, assets_dir));
    for (const auto& r : j.at("rows")) f.rows.push_back({r.at("index").get<int>(), read_polyline(r.at("line"))});
    for (const auto& c : j.at("corridors")) {
      Corridor corridor;
      corridor.index = c.at("index").get<int>();
      corridor.left_row = c.at("left_row").get<int>();
      corridor.right_row = c.at("right_row").get<int>();
      corridor.free_width_m = c.at("free_width_m").get<double>();
      corridor.narrowest_free_width_m = c.at("narrowest_free_width_m").get<double>();
      corridor.centerline = read_polyline(c.at("centerline"));
      f.corridors.push_back(std::move(corridor));
    }
    const auto models = static_cast<int>(f.models.size());
    for (const auto* key : {"plants", "weeds"}) {
      const InstanceKind kind = std::string(key) == "weeds" ? InstanceKind::kWeed : InstanceKind::kLavender;
      for (const auto& p : j.at(key)) {
        Instance instance = read_instance(p, kind);
        if (instance.model < 0 || instance.model >= models) {
          throw InputError(file.string() + ": " + key + ": model index out of range, got " + std::to_string(instance.model));
        }
        (kind == InstanceKind::kWeed ? f.weeds : f.plants).push_back(instance);
      }
    }
    return f;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not a valid field.json (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    throw InputError(file.string() + ": not a valid field.json (" + e.what() + ")");
  }
}

}  // namespace lavender::field
