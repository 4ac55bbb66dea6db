// lavender render WORLD --pose x,y,yaw --out DIR: one RGB-D frame with exact
// labels from a pose in a generated field, as the simulator's camera sees it.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "args.h"
#include "commands.h"
#include "output.h"
#include "lavender/common/error.h"
#include "lavender/config/search_path.h"
#include "lavender/config/visit.h"
#include "lavender/field/generator.h"
#include "lavender/field/catalogue.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/perception/labels.h"
#include "lavender/render/field_view.h"
#include "lavender/render/renderer.h"

namespace lavender::app {
namespace {

// The keys `lavender render` reads from --config and --set.
struct RenderConfig {
  render::CameraParams camera;
  render::LightingParams lighting;
  render::RenderParams render;
  template <class V>
  void visit(V& v) {
    v("camera", camera);
    v("lighting", lighting);
    v("render", render);
  }
};

geometry::Pose2 parse_pose(const std::string& text) {
  std::istringstream in(text);
  geometry::Pose2 p;
  char c1 = 0, c2 = 0;
  if (!(in >> p.x >> c1 >> p.y >> c2 >> p.yaw) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof()) {
    throw InputError("--pose: must be x,y,yaw (m, m, rad), got " + text);
  }
  return p;
}

std::uint64_t parse_u64(const std::string& option, const std::string& text) {
  std::uint64_t x = 0;
  std::size_t used = 0;
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  if (digits) {
    try {
      x = std::stoull(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
  }
  if (!digits || used != text.size()) throw InputError(option + ": must be a non-negative integer, got " + text);
  return x;
}

// Labels in colours for people, BGR: sky blue, soil brown, lavender purple,
// weed green, other grey.
cv::Mat colourise_labels(const cv::Mat& label) {
  static const cv::Vec3b palette[perception::kLabelCount] = {
      {235, 206, 135}, {45, 82, 139}, {211, 85, 186}, {50, 205, 50}, {128, 128, 128}};
  cv::Mat out(label.size(), CV_8UC3);
  for (int r = 0; r < label.rows; ++r) {
    for (int c = 0; c < label.cols; ++c) {
      const int l = label.at<std::uint8_t>(r, c);
      out.at<cv::Vec3b>(r, c) = l < perception::kLabelCount ? palette[l] : cv::Vec3b(255, 255, 255);
    }
  }
  return out;
}

// A base off the terrain would stand on nothing and see only sky.
void check_on_terrain(const field::Terrain& t, const geometry::Pose2& pose, const std::string& text) {
  const double x1 = t.origin_x_m + (t.nx - 1) * t.cell_m, y1 = t.origin_y_m + (t.ny - 1) * t.cell_m;
  if (pose.x >= t.origin_x_m && pose.x <= x1 && pose.y >= t.origin_y_m && pose.y <= y1) return;
  char extent[160];
  std::snprintf(extent, sizeof extent, "must be on the field's terrain (x %.2f to %.2f m, y %.2f to %.2f m)",
                t.origin_x_m, x1, t.origin_y_m, y1);
  throw InputError(std::string("--pose: ") + extent + ", got " + text);
}

}  // namespace

int cmd_render(const Argv& argv) {
  const auto args =
      ArgParser("render",
                "Renders one RGB-D frame with exact labels at a robot pose in a generated field:\n"
                "rgb.png, depth.png (16-bit mm, 0 = no reading), label.png (0 sky, 1 soil,\n"
                "2 lavender (the crop), 3 weed, 4 other), depth_vis.png, label_vis.png, panel.png\n"
                "(colour, labels and depth side by side) and render.json.")
          .positional("WORLD", "world spec, e.g. worlds/tuscania_a.yaml, or a shipped world by its name (tuscania_a)")
          .option("--pose", "X,Y,YAW", "robot base pose on the terrain: m, m, rad (required)")
          .option("--out", "DIR", "output folder (required)")
          .option("--seed", "N", "field generator seed (default 1)")
          .option("--frame-seed", "N", "sensor-noise seed (default 0)")
          .option("--time", "S", "time for the lighting schedule, s (default 0)")
          .option("--config", "FILE", "YAML with camera:, lighting: and render: sections")
          .option("--assets", "DIR", "assets folder with the shipped catalogue plants/models.yaml (default: beside WORLD or its folder, else on the search path)")
          .option("--repeat", "N",
                  "after the first frame, render it N more times and report their median time (default 0)")
          .repeated("--set", "KEY=VALUE",
                    "override a key: camera.*, lighting.* and render.* go to the camera,\n"
                    "      anything else to the world spec (e.g. camera.width=640, rows.count=4)")
          .flag(io::kReplaceFlag, kReplaceHelp)
          .exit_statuses("the frame's files are written")
          .parse(argv);
  if (!args) return kExitOk;
  const auto out = args->value("--out");
  if (!out) throw InputError("lavender render: --out DIR is required");
  const auto pose_text = args->value("--pose");
  if (!pose_text) throw InputError("lavender render: --pose X,Y,YAW is required");
  const geometry::Pose2 pose = parse_pose(*pose_text);
  const std::uint64_t seed = parse_u64("--seed", args->value_or("--seed", "1"));
  const std::uint64_t frame_seed = parse_u64("--frame-seed", args->value_or("--frame-seed", "0"));
  const double time_s = args->double_value_or("--time", 0.0);
  const int repeat = args->int_value_or("--repeat", 0);
  if (repeat < 0) throw InputError("--repeat: must be an integer >= 0, got " + std::to_string(repeat));
  const std::filesystem::path world = config::find_named_cli_path(args->positional()[0], "worlds", "WORLD", "world");
  const std::filesystem::path assets =
      args->value("--assets") ? std::filesystem::path(*args->value("--assets")) : field::assets_folder_for(world);

  // Split the overrides between the camera's document and the world spec.
  std::vector<std::string> camera_sets, world_sets;
  for (const std::string& s : args->values("--set")) {
    const bool camera_key = s.rfind("camera.", 0) == 0 || s.rfind("lighting.", 0) == 0 || s.rfind("render.", 0) == 0;
    (camera_key ? camera_sets : world_sets).push_back(s);
  }
  config::Document doc = args->value("--config") ? config::load_file(*args->value("--config"), "config file")
                                                 : config::from_string("{}", "(defaults)");
  config::apply_overrides(doc, camera_sets);
  const auto cfg = config::read_document<RenderConfig>(doc);
  if (!(time_s >= 0)) throw InputError("--time: must be >= 0, got " + args->value_or("--time", ""));

  const render::DeviceChoice device = render::device_choice_from_env();

  // Everything is validated before the renderer starts.
  const auto t0 = std::chrono::steady_clock::now();
  const field::WorldSpec spec = field::load_world(world, world_spec_sets(world_sets, "render"));
  const field::ModelCatalog catalogue = field::catalogue_for_world(spec, world, assets);
  const mesh::ModelMeshes meshes = field::check_catalogue_meshes(catalogue);  // the field's: its models are the catalogue's
  const field::Field f = field::generate_field(spec, seed, catalogue);
  check_on_terrain(f.terrain, pose, *pose_text);
  const std::filesystem::path dir = *out;
  const io::OutputFolder folder(dir, output_rule(*args, "--out " + dir.string()));
  const auto t1 = std::chrono::steady_clock::now();
  render::Context context(device);
  render::FieldView field_view(context, f, meshes, cfg.render);
  render::View& view = field_view.view();
  const auto t2 = std::chrono::steady_clock::now();
  const Eigen::Isometry3d base = render::base_pose_on_terrain(f.terrain, pose);
  const render::Lighting lighting = cfg.lighting.at(time_s);
  const render::RgbdFrame frame = view.render_from_base(base, cfg.camera, lighting, frame_seed);
  const auto t3 = std::chrono::steady_clock::now();
  const render::RenderStats s = view.last_stats();  // the repeats below reuse the shadow map
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  // Timing only: the repeats' frames are identical to the first and dropped.
  // The first frame draws the shadow map too, so it is not one of the timed frames.
  std::vector<double> times;
  const std::clock_t cpu0 = std::clock();
  for (int i = 0; i < repeat; ++i) {
    const auto a = std::chrono::steady_clock::now();
    view.render_from_base(base, cfg.camera, lighting, frame_seed);
    times.push_back(ms(a, std::chrono::steady_clock::now()));
  }
  const std::clock_t cpu1 = std::clock();

  io::write_rgb(dir / "rgb.png", frame.rgb);
  io::write_depth_mm_png(dir / "depth.png", frame.depth_m);
  io::write_gray(dir / "label.png", frame.label);
  const cv::Mat depth_vis = io::colourise_depth(frame.depth_m, cfg.camera.depth_max_m);
  const cv::Mat label_vis = colourise_labels(frame.label);
  io::write_bgr(dir / "depth_vis.png", depth_vis);
  io::write_bgr(dir / "label_vis.png", label_vis);
  cv::Mat bgr, panel;
  cv::cvtColor(frame.rgb, bgr, cv::COLOR_RGB2BGR);
  cv::hconcat(std::vector<cv::Mat>{bgr, label_vis, depth_vis}, panel);
  io::write_bgr(dir / "panel.png", panel);

  nlohmann::json j;
  j["world"] = world.string();
  j["seed"] = seed;
  j["frame_seed"] = frame_seed;
  j["time_s"] = time_s;
  j["pose"] = {{"x", pose.x}, {"y", pose.y}, {"yaw", pose.yaw}, {"z", base.translation().z()}};
  j["config"] = config::to_json(cfg);
  j["stats"] = {{"triangles", s.triangles},
                {"terrain_triangles", s.terrain_triangles},
                {"shadow_triangles", s.shadow_triangles},
                {"instances_drawn", s.instances_drawn},
                {"instances_culled", s.instances_culled},
                {"instances_per_level", s.instances_per_level},
                {"draw_calls", s.draw_calls}};
  const render::ContextInfo& gl = context.info();
  j["gl"] = {{"platform", gl.platform}, {"device", gl.device}, {"renderer", gl.renderer}, {"version", gl.version}};
  io::write_file_atomic(dir / "render.json", j.dump(2) + "\n");

  std::printf("%s: %d x %d at (%.3f, %.3f, yaw %.3f), %lld + %lld shadow triangles, %d instances drawn\n",
              f.name.c_str(), cfg.camera.width, cfg.camera.height, pose.x, pose.y, pose.yaw,
              static_cast<long long>(s.triangles), static_cast<long long>(s.shadow_triangles), s.instances_drawn);
  std::printf("field + meshes %.0f ms, GL start-up %.0f ms, first frame %.1f ms; %s (%s)\n", ms(t0, t1), ms(t1, t2),
              ms(t2, t3), gl.renderer.c_str(), gl.device.c_str());
  if (!times.empty()) {
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    // Process CPU time counts llvmpipe's threads too, and is less disturbed
    // than wall time by other programs on a shared machine.
    const double cpu_ms = 1000.0 * double(cpu1 - cpu0) / CLOCKS_PER_SEC / double(times.size());
    std::printf("median of %zu frame%s after the first: %.2f ms per frame (%.2f ms of CPU per frame, all threads)\n",
                times.size(), times.size() == 1 ? "" : "s",
                times[times.size() / 2], cpu_ms);
  }
  std::printf("wrote rgb.png, depth.png, label.png, depth_vis.png, label_vis.png, panel.png, render.json in %s\n",
              dir.c_str());
  return kExitOk;
}

}  // namespace lavender::app
