#include "lavender/field/generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "lavender/common/error.h"
#include "lavender/common/rng.h"
#include "row_frame.h"
#include "terrain.h"

namespace lavender::field {
namespace {

using detail::RowFrame;

// Where a plant sits relative to its row, for the corridor widths.
struct Placed {
  double u;       // along row 0's line
  double lateral; // to the left of its row line
  double canopy;  // radius
};

std::string catalogue_names(const ModelCatalog& catalog) {
  std::string out;
  for (const auto& f : catalog.files) out += (out.empty() ? "" : ", ") + f;
  return out.empty() ? "the model catalogue" : out;
}

// The models of `kind` a world names by `key` (plants.models, weeds.models).
std::vector<int> named_models(const ModelCatalog& catalog, const std::vector<std::string>& names, InstanceKind kind,
                              const char* key) {
  std::vector<int> ids;
  for (const auto& name : names) {
    const int i = catalog.index_of(name);
    if (i < 0 || catalog.models[std::size_t(i)].kind != kind) {
      throw InputError(catalogue_names(catalog) + ": has no " + (kind == InstanceKind::kWeed ? "weed" : "crop") +
                       " model " + name + ", needed by " + key);
    }
    ids.push_back(i);
  }
  return ids;
}

// The models a world plants: those it names, else those of its group.
std::vector<int> crop_models(const ModelCatalog& catalog, const PlantsSpec& plants) {
  std::vector<int> ids = named_models(catalog, plants.models, InstanceKind::kLavender, "plants.models");
  if (plants.models.empty()) ids = catalog.find(InstanceKind::kLavender, plants.growth_stage);
  if (ids.empty()) {
    throw InputError(catalogue_names(catalog) + ": has no crop model of group " + plants.growth_stage +
                     ", needed by plants.growth_stage");
  }
  return ids;
}

// The weeds a world draws from, in two pools: the `grass` group's share
// (weeds.grass_share), the rest's; one pool of every weed model when a
// catalogue has no grass, or only grass, or the world names its weeds.
std::array<std::vector<int>, 2> weed_pools(const ModelCatalog& catalog, const WeedsSpec& weeds) {
  std::vector<int> all = named_models(catalog, weeds.models, InstanceKind::kWeed, "weeds.models");
  if (weeds.models.empty()) all = catalog.find(InstanceKind::kWeed);
  if (all.empty()) throw InputError(catalogue_names(catalog) + ": has no weed model, needed by weeds.density_per_m2");
  std::array<std::vector<int>, 2> pools;
  for (int i : all) pools[catalog.models[std::size_t(i)].group == "grass" ? 0 : 1].push_back(i);
  if (!weeds.models.empty() || pools[0].empty() || pools[1].empty()) pools = {all, all};
  return pools;
}

Eigen::Vector2d left_normal(const Eigen::Vector2d& t) { return {-t.y(), t.x()}; }

// Scale draw: mean `mean`, relative sd `sd`, clamped at 3 sd.
double draw_scale(Rng& rng, double mean, double sd) {
  return mean * std::clamp(rng.normal(1, sd), 1 - 3 * sd, 1 + 3 * sd);
}

// Free width at stations every 2 cm: pitch minus how far each bounding row's
// canopies reach into the corridor at that station.
double narrowest_free_width(const std::vector<Placed>& right, const std::vector<Placed>& left, double pitch, double length) {
  const auto reach = [](const std::vector<Placed>& row, double u, double side) {
    double best = 0;
    // Rows are sorted by u and canopies are < 1 m: a window of a metre suffices.
    auto it = std::lower_bound(row.begin(), row.end(), u - 1.0, [](const Placed& p, double x) { return p.u < x; });
    for (; it != row.end() && it->u <= u + 1.0; ++it) {
      const double du = std::abs(it->u - u);
      if (du < it->canopy) best = std::max(best, side * it->lateral + std::sqrt(it->canopy * it->canopy - du * du));
    }
    return best;
  };
  double narrowest = pitch;
  for (double u = 0; u <= length; u += 0.02) {
    narrowest = std::min(narrowest, pitch - reach(right, u, +1) - reach(left, u, -1));
  }
  return narrowest;
}

double mean_reach(const std::vector<Placed>& row, double side) {
  if (row.empty()) return 0;
  double sum = 0;
  for (const auto& p : row) sum += p.canopy + side * p.lateral;
  return sum / static_cast<double>(row.size());
}

// The rows, the corridors' centerlines and the box the terrain covers.
struct Layout {
  std::vector<Row> rows;
  std::vector<Corridor> corridors;
  Eigen::AlignedBox2d box;
};

Layout layout_of(const RowsSpec& rs, const RowFrame& frame) {
  Layout l;
  for (int r = 0; r < rs.count; ++r) l.rows.push_back({r, geometry::Polyline2(frame.line(r * rs.pitch_m))});
  for (int c = 0; c + 1 < rs.count; ++c) {
    Corridor corridor;
    corridor.index = c;
    corridor.right_row = c;
    corridor.left_row = c + 1;
    corridor.centerline = geometry::Polyline2(frame.line((c + 0.5) * rs.pitch_m));
    l.corridors.push_back(std::move(corridor));
  }
  // The terrain covers the rows, a pitch beside the outer ones and the headlands.
  for (const auto& row : l.rows) {
    for (const auto& p : row.line.points()) l.box.extend(p);
  }
  const Eigen::Vector2d pad(rs.headland_m, rs.pitch_m);
  l.box = Eigen::AlignedBox2d(l.box.min() - pad, l.box.max() + pad);
  l.box.extend(Eigen::Vector2d(frame.point(-rs.headland_m, -rs.pitch_m)));
  l.box.extend(Eigen::Vector2d(frame.point(-rs.headland_m, rs.count * rs.pitch_m)));
  l.box.extend(Eigen::Vector2d(frame.point(rs.length_m + rs.headland_m, -rs.pitch_m)));
  l.box.extend(Eigen::Vector2d(frame.point(rs.length_m + rs.headland_m, rs.count * rs.pitch_m)));
  return l;
}

Field field_header(const WorldSpec& spec, std::uint64_t seed) {
  Field f;
  f.seed = seed;
  f.name = spec.name;
  f.row_pitch_m = spec.rows.pitch_m;
  f.row_length_m = spec.rows.length_m;
  f.headland_m = spec.rows.headland_m;
  return f;
}

}  // namespace

Field generate_layout(const WorldSpec& spec) {
  Layout l = layout_of(spec.rows, RowFrame(spec.rows));
  Field f = field_header(spec, 0);
  f.rows = std::move(l.rows);
  f.corridors = std::move(l.corridors);
  f.terrain = detail::terrain_grid(spec.terrain, l.box);
  return f;
}

Field generate_field(const WorldSpec& spec, std::uint64_t seed, const ModelCatalog& catalog) {
  const RowsSpec& rs = spec.rows;
  const RowFrame frame(rs);
  const Rng root(seed);

  Field f = field_header(spec, seed);
  f.models = catalog.models;

  const std::vector<int> lavender = crop_models(catalog, spec.plants);
  // The spec was checked against the nominal stage sizes; this checks the real models.
  double widest = 0;
  for (int m : lavender) widest = std::max(widest, 2 * f.models[m].canopy_radius_m);
  widest *= spec.plants.size_scale * (1 + 3 * spec.plants.size_sd);
  if (widest >= rs.pitch_m) {
    std::ostringstream msg;
    msg << spec.source << ": rows.pitch_m: must be wider than the widest " << spec.plants.growth_stage
        << " canopy of the models (" << widest << " m), got " << rs.pitch_m;
    throw InputError(msg.str());
  }

  Layout layout = layout_of(rs, frame);
  f.rows = std::move(layout.rows);
  f.corridors = std::move(layout.corridors);
  f.terrain = detail::make_terrain(spec, frame, layout.box, root);

  // Plants: slots every plant_spacing_m along each row line, centred on it.
  std::vector<std::vector<Placed>> placed(static_cast<std::size_t>(rs.count));
  const Rng plants_rng = root.stream("plants");
  for (int r = 0; r < rs.count; ++r) {
    Rng rng = plants_rng.stream("row " + std::to_string(r));
    const geometry::Polyline2& line = f.rows[r].line;
    const double length = line.length();
    const int slots = static_cast<int>(std::floor(length / rs.plant_spacing_m + 1e-9));
    const double first = (length - (slots - 1) * rs.plant_spacing_m) / 2;
    int skip = 0;
    for (int k = 0; k < slots; ++k) {
      // Every slot draws the same numbers, placed or not, so a gap never
      // shifts the plants after it.
      const bool gap_starts = rng.bernoulli(rs.gap_probability);
      const double along = rng.normal(0, rs.jitter_m), across = rng.normal(0, rs.jitter_m);
      const int variant = rng.uniform_int(0, static_cast<int>(lavender.size()) - 1);
      const double yaw = rng.uniform(-M_PI, M_PI);
      const double scale = draw_scale(rng, spec.plants.size_scale, spec.plants.size_sd);
      const double brightness = rng.normal(0, spec.plants.tint_sd), hue = rng.normal(0, spec.plants.tint_sd / 2);
      if (skip > 0) {
        --skip;
        continue;
      }
      if (gap_starts) {
        skip = rs.gap_length_plants - 1;
        continue;
      }
      const double s = first + k * rs.plant_spacing_m + along;
      const Eigen::Vector2d xy = line.point_at(s) + across * left_normal(line.tangent_at(s));
      const Model& model = f.models[lavender[variant]];
      Instance p;
      p.kind = InstanceKind::kLavender;
      p.model = lavender[variant];
      p.position = {xy.x(), xy.y(), f.terrain.height_at(xy.x(), xy.y())};
      p.yaw_rad = yaw;
      p.scale = scale;
      p.height_m = model.height_m * scale;
      p.canopy_radius_m = model.canopy_radius_m * scale;
      p.core_radius_m = model.core_radius_m * scale;
      p.core_height_m = model.core_height_m > 0 ? model.core_height_m * scale : p.height_m;
      // Flower colour varies in brightness and between blue and red violet.
      const auto channel = [](double x) { return static_cast<float>(std::clamp(1 + x, 0.6, 1.4)); };
      p.tint = {channel(brightness + hue), channel(brightness), channel(brightness - hue)};
      p.row = r;
      p.blocking = true;
      f.plants.push_back(p);
      placed[r].push_back({s * rs.length_m / length, across, p.canopy_radius_m});
    }
  }

  for (auto& corridor : f.corridors) {
    const auto& right = placed[corridor.right_row];
    const auto& left = placed[corridor.left_row];
    corridor.free_width_m = rs.pitch_m - mean_reach(right, +1) - mean_reach(left, -1);
    corridor.narrowest_free_width_m = narrowest_free_width(right, left, rs.pitch_m, rs.length_m);
  }

  // Weeds: uniform over the chosen part of the rows' area, in row coordinates.
  const WeedsSpec& ws = spec.weeds;
  if (ws.density_per_m2 > 0) {
    double reach = 0;  // mean canopy radius: where "rows" ends and "corridor" begins
    for (int m : lavender) reach += f.models[m].canopy_radius_m;
    reach = std::min(reach / static_cast<double>(lavender.size()) * spec.plants.size_scale, rs.pitch_m / 2);
    const double band = ws.where == "rows" ? 2 * reach : ws.where == "corridor" ? rs.pitch_m - 2 * reach : rs.pitch_m;
    const auto count = static_cast<long>(std::llround(ws.density_per_m2 * rs.length_m * rs.count * band));
    const auto [grass, others] = weed_pools(catalog, ws);
    Rng rng = root.stream("weeds");
    for (long w = 0; w < count; ++w) {
      double u = 0, v = 0, across = 0;
      int nearest = 0;
      for (int attempt = 0; attempt < 1000; ++attempt) {
        u = rng.uniform(0, rs.length_m);
        v = rng.uniform(-rs.pitch_m / 2, (rs.count - 0.5) * rs.pitch_m);
        nearest = std::clamp(static_cast<int>(std::lround(v / rs.pitch_m)), 0, rs.count - 1);
        across = std::abs(v - nearest * rs.pitch_m);
        if (ws.where == "both" || (ws.where == "rows") == (across <= reach)) break;
      }
      const bool is_grass = rng.bernoulli(ws.grass_share);
      const std::vector<int>& group = is_grass ? grass : others;
      const int id = group[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(group.size()) - 1))];
      const Model& model = f.models[id];
      const double height = rng.uniform(ws.min_height_m, ws.max_height_m);
      const Eigen::Vector2d xy = frame.point(u, v);
      Instance p;
      p.kind = InstanceKind::kWeed;
      p.model = id;
      p.position = {xy.x(), xy.y(), f.terrain.height_at(xy.x(), xy.y())};
      p.yaw_rad = rng.uniform(-M_PI, M_PI);
      p.scale = height / model.height_m;
      p.height_m = height;
      p.canopy_radius_m = model.canopy_radius_m * p.scale;
      p.core_radius_m = model.core_radius_m * p.scale;
      p.core_height_m = model.core_height_m > 0 ? model.core_height_m * p.scale : p.height_m;
      const float tone = static_cast<float>(std::clamp(rng.normal(1, 0.08), 0.7, 1.3));
      p.tint = {tone, tone, tone};
      p.row = across <= reach ? nearest : -1;
      p.blocking = ws.blocking;
      f.weeds.push_back(p);
    }
  }
  return f;
}

Field generate_field(const WorldSpec& spec, std::uint64_t seed, const std::filesystem::path& world_file) {
  return generate_field(spec, seed, catalogue_for_world(spec, world_file));
}

}  // namespace lavender::field
