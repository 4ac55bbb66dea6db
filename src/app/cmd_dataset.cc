// lavender dataset: renders a labelled segmentation dataset (RGB, crop mask
// from the exact labels, depth, index.jsonl with per-frame conditions,
// dataset.json with the command and seed that made it) in the
// layout of include/lavender/nn/dataset.h, with domain randomisation. A
// dataset is a function of (worlds, frames, seed, frames per field).
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "output.h"
#include "lavender/common/error.h"
#include "lavender/common/rng.h"
#include "lavender/config/search_path.h"
#include "lavender/field/generator.h"
#include "lavender/field/catalogue.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/nn/dataset.h"
#include "lavender/perception/labels.h"
#include "lavender/render/noise.h"
#include "lavender/render/field_view.h"
#include "lavender/render/renderer.h"

namespace lavender::app {
namespace {

// passing_clouds: clouds drifting over the sun within one field's frames
// (the direct light comes and goes from frame to frame, as in a sequence).
const std::vector<std::string> kLightings = {"nominal", "low_sun", "overcast", "passing_clouds"};

std::string vec3(double a, double b, double c) {
  std::ostringstream out;
  out << "[" << a << "," << b << "," << c << "]";
  return out.str();
}

std::string colour(double r, double g, double b) {
  return vec3(std::clamp(r, 0.0, 1.0), std::clamp(g, 0.0, 1.0), std::clamp(b, 0.0, 1.0));
}

// One field's passing clouds: the sun stays put while the cover follows a
// sine over the field's frame index k, clipped to [0, 1].
struct CloudTrack {
  double sun_elevation_deg = 45, sun_azimuth_deg = 0, sun_strength = 1.6;
  double mean = 0.5, amplitude = 0.4, period_frames = 10, phase = 0;
  double cover(int k) const {
    return std::clamp(mean + amplitude * std::sin(2 * M_PI * k / period_frames + phase), 0.0, 1.0);
  }
};

// The field-level randomisation, as world-spec overrides: growth stage
// (young rows more often: the hardest ones), flower colour spread, soil and
// grass colour, weeds (density and where: corridors, rows or both), and the
// field's passing clouds.
struct FieldDraw {
  std::vector<std::string> overrides;  // the growth stage first (see the fallback in cmd_dataset)
  std::string weeds;                   // none | sparse | medium | dense
  std::string weeds_where;             // none | corridor | rows | both
  std::string grass;                   // few | many (patches of grass on the ground)
  CloudTrack clouds;
};

FieldDraw draw_field(Rng& rng) {
  FieldDraw d;
  const double stage = rng.uniform();
  d.overrides.push_back(std::string("plants.growth_stage=") +
                        (stage < 0.45 ? "young" : (stage < 0.7 ? "mature" : "blooming")));
  d.overrides.push_back("plants.tint_sd=" + std::to_string(rng.uniform(0.03, 0.15)));
  const double soil = rng.uniform(0.5, 1.5), warm = rng.uniform(0.85, 1.15);
  d.overrides.push_back("terrain.soil_colour=" + colour(0.45 * soil * warm, 0.36 * soil, 0.27 * soil / warm));
  // Grass from fresh green to dry straw, darker or lighter.
  const double dry = rng.uniform(), bright = rng.uniform(0.7, 1.2);
  const auto mix = [dry, bright](double green, double straw) { return bright * (green + dry * (straw - green)); };
  d.overrides.push_back("terrain.grass_colour=" + colour(mix(0.30, 0.55), mix(0.42, 0.50), mix(0.20, 0.30)));
  const double patches = rng.uniform(0.0, 0.35);
  d.grass = patches < 0.12 ? "few" : "many";
  d.overrides.push_back("terrain.grass_patches=" + std::to_string(patches));
  const double u = rng.uniform();
  d.weeds = u < 0.25 ? "none" : (u < 0.5 ? "sparse" : (u < 0.75 ? "medium" : "dense"));
  const double density = d.weeds == "none" ? 0.0 : (d.weeds == "sparse" ? 0.4 : (d.weeds == "medium" ? 0.9 : 1.6));
  static const char* places[] = {"corridor", "rows", "both"};
  const char* where = places[rng.uniform_int(0, 2)];
  d.weeds_where = d.weeds == "none" ? "none" : where;
  d.overrides.push_back("weeds.density_per_m2=" + std::to_string(density));
  d.overrides.push_back(std::string("weeds.where=") + where);
  d.clouds.sun_elevation_deg = rng.uniform(25, 65);
  d.clouds.sun_azimuth_deg = rng.uniform(0, 360);
  d.clouds.sun_strength = 1.6 * rng.uniform(0.9, 1.2);
  d.clouds.mean = rng.uniform(0.3, 0.7);
  d.clouds.amplitude = rng.uniform(0.3, 0.6);
  d.clouds.period_frames = rng.uniform(5, 15);
  d.clouds.phase = rng.uniform(0, 2 * M_PI);
  return d;
}

// Sun, sky and clouds for frame k of a field: nominal (sun well up, few
// clouds), low sun (long shadows, warm grazing light), overcast, or the
// field's passing clouds at k.
render::LightingParams draw_lighting(const std::string& kind, const CloudTrack& clouds, int k, Rng& rng) {
  render::LightingParams l;
  l.sun_azimuth_deg = rng.uniform(0, 360);
  if (kind == "nominal") {
    l.sun_elevation_deg = rng.uniform(35, 70);
    l.cloud_cover = rng.uniform(0.0, 0.5);
  } else if (kind == "low_sun") {
    l.sun_elevation_deg = rng.uniform(4, 15);
    l.cloud_cover = rng.uniform(0.0, 0.2);
  } else if (kind == "overcast") {
    l.sun_elevation_deg = rng.uniform(20, 70);
    l.cloud_cover = rng.uniform(0.8, 1.0);
  } else {
    l.sun_azimuth_deg = clouds.sun_azimuth_deg;
    l.sun_elevation_deg = clouds.sun_elevation_deg;
    l.cloud_cover = clouds.cover(k);
  }
  l.sun_strength = (kind == "passing_clouds" ? clouds.sun_strength : 1.6) * rng.uniform(0.8, 1.2);
  l.ambient = 0.4 * rng.uniform(0.8, 1.2);
  return l;
}

// Camera mount, body roll and sensor around the D435 defaults: exposure
// (from 0.6x to 1.6x), white balance (a warm-cool shift with a little green
// tint) and noise.
struct CameraDraw {
  render::CameraParams camera;
  double roll_deg = 0;
  std::array<double, 3> gains{1, 1, 1};  // white balance, applied to the encoded image
  std::string exposure, white_balance, tilt;  // the conditions: under|normal|over, warm|neutral|cool, small|large
};

CameraDraw draw_camera(Rng& rng) {
  CameraDraw d;
  render::CameraParams& c = d.camera;
  c.mount.height_m += rng.uniform(-0.05, 0.05);
  const double pitch = rng.uniform(-8, 8);
  c.mount.pitch_deg += pitch;
  d.roll_deg = rng.uniform(-5, 5);
  d.tilt = std::abs(pitch) > 4 || std::abs(d.roll_deg) > 2.5 ? "large" : "small";
  c.rgb_noise = rng.uniform(0, 3);
  c.exposure = std::exp(rng.uniform(std::log(0.6), std::log(1.6)));
  d.exposure = c.exposure < 0.8 ? "under" : (c.exposure > 1.25 ? "over" : "normal");
  const double shift = rng.uniform(-1, 1);
  d.gains = {1 + 0.2 * shift, 1 + rng.uniform(-0.05, 0.05), 1 - 0.2 * shift};
  d.white_balance = shift > 1.0 / 3 ? "warm" : (shift < -1.0 / 3 ? "cool" : "neutral");
  c.depth_noise.sigma_at_1m_m = 0.002;
  c.depth_noise.hole_fraction = 0.01;
  return d;
}

// A robot-like pose: in a corridor, near its centerline, facing along it.
geometry::Pose2 draw_pose(const field::Field& f, Rng& rng) {
  const field::Corridor& c = f.corridors[rng.uniform_int(0, static_cast<int>(f.corridors.size()) - 1)];
  const double s = rng.uniform(0, c.centerline.length());
  const Eigen::Vector2d p = c.centerline.point_at(s), t = c.centerline.tangent_at(s);
  const double lateral = std::clamp(rng.normal(0, 0.08), -0.2, 0.2);
  const double yaw = std::atan2(t.y(), t.x()) + std::clamp(rng.normal(0, 0.12), -0.35, 0.35);
  return {p.x() - t.y() * lateral, p.y() + t.x() * lateral, yaw};
}

}  // namespace

int cmd_dataset(const Argv& argv) {
  const auto args =
      ArgParser("dataset",
                "Renders a labelled segmentation dataset: NNNNNN_rgb.png, NNNNNN_mask.png (lavender = 255\n"
                "from the exact labels), NNNNNN_depth.png (16-bit mm), index.jsonl with each frame's\n"
                "conditions (lighting, growth_stage, weeds, weeds_where, grass, exposure, white_balance,\n"
                "camera_tilt, world) and dataset.json (this command and its seed, which model cards\n"
                "name), at robot-like poses in the corridors, with randomised growth stage, flower,\n"
                "soil and grass colour, weeds (in the corridors, the rows or both), sun and clouds\n"
                "(passing_clouds: the cover changing from frame to frame within a field), camera\n"
                "height, pitch and roll, exposure, white balance and sensor noise. Frames cycle through\n"
                "the worlds, one field (and one randomisation) per --frames-per-field frames.")
          .repeated("--worlds", "FILE", "world spec (required; repeat for several)")
          .option("--frames", "N", "frames to render (required)")
          .option("--seed", "S", "seed of everything (default 1)")
          .option("--out", "DIR", "output folder (required)")
          .option("--frames-per-field", "N", "frames from each generated field (default 20)")
          .option("--lighting", "LIST", "lighting kinds to draw from, comma-separated (default nominal,low_sun,overcast,passing_clouds)")
          .flag(io::kReplaceFlag, kReplaceHelp)
          .exit_statuses("the dataset is written")
          .parse(argv);
  if (!args) return kExitOk;
  std::vector<std::string> worlds;
  for (const auto& w : args->values("--worlds")) worlds.push_back(config::find_named_cli_path(w, "worlds", "--worlds", "world").string());
  const auto out = args->value("--out");
  if (worlds.empty()) throw InputError("lavender dataset: --worlds FILE is required");
  if (!out) throw InputError("lavender dataset: --out DIR is required");
  if (!args->value("--frames")) throw InputError("lavender dataset: --frames N is required");
  const int frames = args->int_value_or("--frames", 0);
  const int per_field = args->int_value_or("--frames-per-field", 20);
  if (frames < 1) throw InputError("--frames: must be an integer >= 1, got " + std::to_string(frames));
  if (per_field < 1) throw InputError("--frames-per-field: must be an integer >= 1, got " + std::to_string(per_field));
  const std::string seed_text = args->value_or("--seed", "1");
  if (seed_text.empty() || seed_text.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("--seed: must be a non-negative integer, got " + seed_text);
  }
  const std::uint64_t seed = std::stoull(seed_text);
  std::vector<std::string> lightings;
  {
    const std::string list = args->value_or("--lighting", "nominal,low_sun,overcast,passing_clouds");
    // A comma after the list makes getline return its last name, empty ones included ("a," ends in "").
    std::stringstream in(list + ",");
    for (std::string k; std::getline(in, k, ',');) {
      if (std::find(kLightings.begin(), kLightings.end(), k) == kLightings.end()) {
        throw InputError("--lighting: must list nominal, low_sun, overcast or passing_clouds, got " +
                         (k.empty() ? "an empty name in \"" + list + "\"" : k));
      }
      lightings.push_back(k);
    }
  }
  // Every world and its models checked before any work.
  std::vector<field::ModelCatalog> catalogues;
  std::vector<mesh::ModelMeshes> meshes;  // each world's, for every field of it
  for (const auto& w : worlds) {
    catalogues.push_back(field::catalogue_for_world(field::load_world(w), w));
    meshes.push_back(field::check_catalogue_meshes(catalogues.back()));
  }

  const std::filesystem::path dir = *out;
  const io::OutputFolder folder(dir, output_rule(*args, "--out " + dir.string()));
  const Rng root(seed);
  std::string index;
  render::Context context;  // one for every field's scene
  for (int first = 0, field_number = 0; first < frames; first += per_field, ++field_number) {
    const std::string& world = worlds[field_number % worlds.size()];
    Rng field_rng = root.stream("field " + std::to_string(field_number));
    const FieldDraw draw = draw_field(field_rng);
    const std::uint64_t field_seed = field_rng.next_u64() >> 16;  // readable in the index
    // A drawn stage may not fit a narrow world's pitch, and a world with its
    // own catalogue has its own groups; then keep the world's own.
    const std::size_t world_index = std::size_t(field_number) % worlds.size();
    const field::ModelCatalog& catalogue = catalogues[world_index];
    const std::vector<std::string> without_stage(draw.overrides.begin() + 1, draw.overrides.end());
    field::WorldSpec spec;
    try {
      spec = field::load_world(world, draw.overrides);
      if (!spec.plants.catalogue.empty() || !spec.plants.models.empty()) spec = field::load_world(world, without_stage);
    } catch (const InputError&) {
      spec = field::load_world(world, without_stage);
    }
    const field::Field f = field::generate_field(spec, field_seed, catalogue);
    render::FieldView field_view(context, f, meshes[world_index]);  // f's models are its catalogue's
    render::View& view = field_view.view();
    for (int i = first; i < std::min(frames, first + per_field); ++i) {
      Rng rng = root.stream("frame " + std::to_string(i));
      const std::string& kind = lightings[rng.uniform_int(0, static_cast<int>(lightings.size()) - 1)];
      const render::LightingParams lighting = draw_lighting(kind, draw.clouds, i - first, rng);
      const CameraDraw cam = draw_camera(rng);
      const render::CameraParams& camera = cam.camera;
      const geometry::Pose2 pose = draw_pose(f, rng);
      const std::uint64_t frame_seed = rng.next_u64();
      // The body rolled about its own x, as on a bumpy furrow.
      const Eigen::Isometry3d base = render::base_pose_on_terrain(f.terrain, pose) *
                                     Eigen::AngleAxisd(cam.roll_deg * M_PI / 180, Eigen::Vector3d::UnitX());
      render::RgbdFrame frame = view.render_from_base(base, camera, lighting.at(0.0), frame_seed);
      render::apply_channel_gains(frame.rgb, cam.gains);
      const std::string id = nn::frame_id(i);
      const cv::Mat mask = frame.label == static_cast<int>(perception::Label::kLavender);  // 0 / 255
      io::write_rgb(nn::rgb_path(dir, id), frame.rgb);
      io::write_gray(nn::mask_path(dir, id), mask);
      io::write_depth_mm_png(nn::depth_path(dir, id), frame.depth_m);
      nlohmann::json j = {
          {"frame", id},
          {"conditions",
           {{"lighting", kind},
            {"growth_stage", spec.plants.growth_stage},
            {"catalogue", catalogue.files.front()},
            {"weeds_catalogue", catalogue.files.back()},
            {"weeds", draw.weeds},
            {"weeds_where", draw.weeds_where},
            {"grass", draw.grass},
            {"exposure", cam.exposure},
            {"white_balance", cam.white_balance},
            {"camera_tilt", cam.tilt},
            {"world", spec.name}}},
          {"world_file", world},
          {"field_seed", field_seed},
          {"frame_seed", frame_seed},
          {"pose", {{"x", pose.x}, {"y", pose.y}, {"yaw", pose.yaw}}},
          {"sun_elevation_deg", lighting.sun_elevation_deg},
          {"cloud_cover", lighting.cloud_cover},
          {"sun_strength", lighting.sun_strength},
          {"camera_height_m", camera.mount.height_m},
          {"camera_pitch_deg", camera.mount.pitch_deg},
          {"camera_roll_deg", cam.roll_deg},
          {"exposure", camera.exposure},
          {"white_balance_gains", cam.gains},
          {"crop_share", cv::countNonZero(mask) / static_cast<double>(mask.total())}};
      index += j.dump() + "\n";
    }
    std::cerr << "dataset: " << std::min(frames, first + per_field) << "/" << frames << " frames (" << spec.name
              << ", " << spec.plants.growth_stage << ", weeds " << draw.weeds << " in " << draw.weeds_where << ")\n";
  }
  // How the folder was made, for model cards: the command without the
  // folder's own path (see include/lavender/nn/dataset.h).
  std::string command = "lavender dataset";
  for (const auto& w : worlds) command += " --worlds " + w;
  command += " --frames " + std::to_string(frames) + " --seed " + std::to_string(seed);
  if (args->value("--frames-per-field")) command += " --frames-per-field " + std::to_string(per_field);
  if (const auto l = args->value("--lighting")) command += " --lighting " + *l;
  command += " --out DIR";
  io::write_file_atomic(dir / nn::kProvenanceFile, nlohmann::json{{"command", command}, {"seed", seed}}.dump(2) + "\n");
  // The index last and atomically: a folder with an index is complete.
  io::write_file_atomic(dir / nn::kIndexFile, index);
  std::cout << "wrote " << frames << " frames to " << dir.string() << "\n";
  return kExitOk;
}

}  // namespace lavender::app
