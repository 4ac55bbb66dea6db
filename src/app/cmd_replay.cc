// lavender replay DIR|BAG: segmentation and the controller on recorded
// frames (a folder, or a ROS bag's image topics), one JSON object per frame
// on standard output; lavender export-bag BAG: a bag's frames as a folder.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "output.h"
#include "lavender/bag/reader.h"
#include "lavender/common/error.h"
#include "lavender/config/visit.h"
#include "lavender/control/row_follower.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/perception/params.h"
#include "lavender/replay/overlay.h"
#include "lavender/replay/recording.h"
#include "lavender/sim/controller_camera.h"
#include "lavender/nn/segmenters.h"

namespace lavender::app {
namespace {

struct ReplayConfig {
  control::ControllerParams controller;
  perception::PerceptionParams perception;
  // The recording camera's calibration (controller.mode: robust reads it);
  // a bag's camera_info and /tf_static replace it.
  render::CameraParams camera;
  // Frames are this far apart: a folder (or a bag without /odom) carries no
  // wheel odometry, so the robust follower takes the robot to have moved as
  // it commanded.
  double frame_rate_hz = 15.0;
  template <class V>
  void visit(V& v) {
    v("controller", controller);
    v("perception", perception);
    v("camera", camera);
    v("frame_rate_hz", frame_rate_hz, config::positive());
  }
};

nlohmann::json frame_json(long long index, const control::Decision& d) {
  nlohmann::json j;
  j["frame"] = index;
  j["cluster"] = d.cluster ? nlohmann::json::array({d.cluster->first, d.cluster->last}) : nlohmann::json();
  j["end_of_row"] = d.end_of_row;
  j["d"] = d.d_px ? nlohmann::json(*d.d_px) : nlohmann::json();
  j["v"] = d.command.v;
  j["omega"] = d.command.omega;
  if (d.row) {
    j["row"] = {{"lateral_m", d.row->lateral_m},     {"heading_rad", d.row->heading_rad},
                {"half_width_m", d.row->half_width_m}, {"left_seen", d.row->left_seen},
                {"right_seen", d.row->right_seen},   {"unseen_m", d.row->unseen_m}};
  }
  return j;
}

// The bag topic options of replay and export-bag.
ArgParser& topic_options(ArgParser& parser) {
  const bag::Topics defaults;
  return parser.option("--rgb-topic", "TOPIC", "colour images, rgb8 or bgr8 (default " + defaults.rgb + ")")
      .option("--depth-topic", "TOPIC", "depth aligned to colour, 16UC1 mm or 32FC1 m (default " + defaults.depth + ")")
      .option("--mask-topic", "TOPIC", "recorded masks, mono8, nonzero = crop (default " + defaults.mask + ")");
}

bag::Topics topics_of(const Args& args) {
  bag::Topics t;
  t.rgb = args.value_or("--rgb-topic", t.rgb);
  t.depth = args.value_or("--depth-topic", t.depth);
  t.mask = args.value_or("--mask-topic", t.mask);
  return t;
}

// The configuration options of replay and export-bag (which reads
// controller.depth_threshold_m of the replay the folder is for).
ArgParser& config_options(ArgParser& parser) {
  return parser.option("--config", "FILE", "YAML file with controller:, perception: and camera: sections")
      .repeated("--set", "KEY=VALUE", "override one key, e.g. controller.window=5");
}

config::Document config_document(const Args& args) {
  config::Document doc = args.value("--config") ? config::load_file(*args.value("--config"), "config file")
                                                : config::from_string("{}", "(defaults)");
  if (const auto s = args.value("--segmenter")) config::apply_override(doc, "perception.segmenter=" + *s);
  config::apply_overrides(doc, args.values("--set"));
  return doc;
}

// A bag by its name, or by ROS 1's magic line (a bag renamed); anything else
// is taken for a folder and refused as one.
bool is_bag(const std::filesystem::path& input) {
  if (input.extension() == ".bag") return true;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(input, ec)) return false;
  char magic[9] = {};
  std::ifstream(input, std::ios::binary).read(magic, sizeof magic);
  return std::string(magic, sizeof magic) == "#ROSBAG V";
}

// Frames in order, each loaded at the perception size when asked for.
struct Frames {
  std::vector<long long> index;
  std::vector<bool> masked;                               // the frame has a recorded mask
  std::vector<std::optional<geometry::Pose2>> odometry;   // empty: none recorded
  std::optional<bag::Calibration> calibration;            // a bag's
  std::function<perception::Frame(std::size_t)> load;
};

Frames folder_frames(const std::filesystem::path& dir, const replay::RecordingNeeds& needs, int w, int h) {
  auto files = std::make_shared<std::vector<replay::FrameFiles>>(replay::scan_recording(dir, needs));
  // Every frame is read once before any output, so bad input fails before work starts.
  for (const auto& f : *files) replay::load_frame(f, needs, w, h);
  Frames out;
  for (const auto& f : *files) {
    out.index.push_back(f.index);
    out.masked.push_back(f.mask.has_value());
  }
  out.load = [files, needs, w, h](std::size_t i) { return replay::load_frame((*files)[i], needs, w, h); };
  return out;
}

// A bag is checked through when opened (bag/reader.h).
Frames bag_frames(const std::filesystem::path& file, const bag::Topics& topics, const replay::RecordingNeeds& needs,
                  int w, int h) {
  auto frames = std::make_shared<bag::BagFrames>(file, topics, bag::FrameNeeds{.rgb = needs.rgb, .mask = needs.mask});
  if (frames->unpaired() > 0) {
    std::cerr << "lavender replay: " << file.string() << ": " << frames->unpaired()
              << " frame(s) without a depth image within half a frame period skipped\n";
  }
  Frames out;
  bool odometry = false;
  for (std::size_t i = 0; i < frames->size(); ++i) {
    out.index.push_back(static_cast<long long>(i));
    out.masked.push_back(frames->masked(i));
    out.odometry.push_back(frames->odometry(i));
    odometry = odometry || out.odometry.back();
  }
  if (!odometry) out.odometry.clear();
  out.calibration = frames->calibration();
  out.load = [frames, w, h](std::size_t i) {
    const perception::Frame f = frames->load(i);
    return replay::fit_frame(f.rgb, f.depth_m, f.mask, w, h);
  };
  return out;
}

// The controller's camera: a bag's calibration where it has one (a camera.*
// key it replaces is refused rather than ignored), else camera.*.
control::CameraGeometry replay_camera(const ReplayConfig& cfg, const config::Document& doc, const Frames& frames,
                                      const std::filesystem::path& input, int w, int h) {
  if (!frames.calibration) return sim::controller_camera(cfg.camera, w, h);
  const bag::Calibration& c = *frames.calibration;
  std::vector<std::string> replaced = {"camera.width", "camera.height", "camera.hfov_deg", "camera.vfov_deg"};
  if (c.base_from_camera) replaced.push_back("camera.mount");
  for (const auto& key : replaced) {
    if (!config::find(doc.root, key).IsDefined()) continue;
    std::string named = key, origin = doc.origin_of(key);
    for (const auto& [path, from] : doc.overridden) {
      if (path.rfind(key, 0) == 0) named = path, origin = from;  // camera.mount.pitch_deg, say
    }
    throw InputError(origin + ": " + named + ": " + input.string() +
                     " has the camera's calibration (camera_info, /tf_static), which replay reads instead");
  }
  const render::Intrinsics k{c.width, c.height, c.fx, c.fy, c.cx, c.cy};
  return sim::controller_camera(k, c.base_from_camera.value_or(render::base_from_camera(cfg.camera.mount)), w, h);
}

}  // namespace

int cmd_replay(const Argv& argv) {
  ArgParser parser("replay", "Runs segmentation and the row follower (controller.mode) on a folder of recorded\n"
                            "frames (NNNNNN_rgb.png, NNNNNN_depth.png in 16-bit mm, NNNNNN_mask.png)\n"
                            "in index order, or on a ROS bag's colour and depth images paired by stamp,\n"
                            "printing one JSON object per frame.");
  const auto args = config_options(topic_options(parser))
                        .positional("DIR|BAG", "folder of recorded frames, or a ROS 1 bag (.bag)")
                        .option("--segmenter", "mask|colour|nn|torchscript",
                                "how masks are made (default: perception.segmenter, nn; torchscript: perception.torchscript.*)")
                        .option("--overlay", "DIR", "write a picture of each frame's decision there")
                        .flag(io::kReplaceFlag, "replace what the --overlay folder holds")
                        .exit_statuses("every frame was replayed")
                        .parse(argv);
  if (!args) return kExitOk;

  const config::Document doc = config_document(*args);
  const auto cfg = config::read_document<ReplayConfig>(doc);
  if (cfg.perception.segmenter == "oracle") {
    throw InputError("perception.segmenter: oracle needs rendered labels; for recorded masks use mask");
  }
  if (cfg.perception.segmenter == "external" || cfg.controller.mode == "external") {
    throw InputError(std::string(cfg.controller.mode == "external" ? "controller.mode" : "perception.segmenter") +
                     ": external processes run with lavender run (docs/external.md), not in replay");
  }

  const replay::RecordingNeeds needs{.rgb = cfg.perception.segmenter != "mask",
                                     .mask = cfg.perception.segmenter == "mask"};
  const int w = cfg.perception.width, h = cfg.perception.height;
  const std::filesystem::path input = args->positional()[0];
  const bool bag_input = is_bag(input);
  if (!bag_input) {
    for (const char* o : {"--rgb-topic", "--depth-topic", "--mask-topic"}) {
      if (args->value(o)) throw InputError(std::string(o) + ": only for a bag, but " + input.string() + " is a folder");
    }
  }
  const Frames frames = bag_input ? bag_frames(input, topics_of(*args), needs, w, h) : folder_frames(input, needs, w, h);

  // Frames recorded without a mask (a coverage run's leave and headland:
  // nothing segmented there, another controller drove) are not the row
  // follower's; the loop gave each corridor a new follower, so after such a
  // stretch replay starts a new one too.
  const bool skip_unmasked = needs.mask;
  const auto unmasked = static_cast<std::size_t>(std::count(frames.masked.begin(), frames.masked.end(), false));
  if (skip_unmasked && unmasked > 0) {
    std::cerr << "lavender replay: " << input.string() << ": " << unmasked
              << " frame(s) without a mask skipped (recorded where nothing segmented, e.g. a coverage run's "
                 "headland); the row follower starts anew after each such stretch\n";
  }

  auto segmenter = nn::make_segmenter(cfg.perception);
  const control::CameraGeometry camera = replay_camera(cfg, doc, frames, input, w, h);
  std::optional<control::RowFollower> controller;
  geometry::Pose2 moved;  // as commanded: what the robust follower takes for odometry without a recorded one
  const auto overlay_dir = args->value("--overlay");
  std::optional<io::OutputFolder> overlay_folder;
  if (overlay_dir) overlay_folder.emplace(*overlay_dir, output_rule(*args, "--overlay " + *overlay_dir));
  for (std::size_t i = 0; i < frames.index.size(); ++i) {
    if (skip_unmasked && !frames.masked[i]) {
      controller.reset();
      continue;
    }
    if (!controller) controller.emplace(cfg.controller, camera), moved = {};
    const perception::Frame frame = frames.load(i);
    const cv::Mat mask = segmenter->segment(frame);
    const control::Decision decision =
        controller->step(mask, frame.depth_m, frames.odometry.empty() ? std::optional(moved) : frames.odometry[i]);
    const double dt = 1.0 / cfg.frame_rate_hz;
    moved.x += decision.command.v * dt * std::cos(moved.yaw + 0.5 * decision.command.omega * dt);
    moved.y += decision.command.v * dt * std::sin(moved.yaw + 0.5 * decision.command.omega * dt);
    moved.yaw = geometry::wrap_angle(moved.yaw + decision.command.omega * dt);
    std::cout << frame_json(frames.index[i], decision).dump() << "\n";
    if (overlay_dir) {
      char name[32];
      std::snprintf(name, sizeof name, "%06lld_overlay.png", frames.index[i]);
      io::write_bgr(std::filesystem::path(*overlay_dir) / name,
                    replay::draw_decision(frame.rgb, mask, decision, cfg.controller));
    }
  }
  std::cout.flush();
  return kExitOk;
}

int cmd_export_bag(const Argv& argv) {
  ArgParser parser("export-bag", "Writes a ROS bag's camera frames as a replay folder: NNNNNN_rgb.png,\n"
                                 "NNNNNN_depth.png (16-bit mm) and NNNNNN_mask.png where the bag has a mask,\n"
                                 "the frames without one in no_mask.txt, colour and depth paired by stamp as\n"
                                 "lavender replay pairs them. Depth is rounded to the mm keeping each pixel on\n"
                                 "its side of controller.depth_threshold_m (--config, --set: as for the replay).");
  const auto args = config_options(topic_options(parser))
                        .positional("BAG", "a ROS 1 bag")
                        .option("--out", "DIR", "the folder to write (created; one that holds anything is refused)")
                        .flag(io::kReplaceFlag, kReplaceHelp)
                        .exit_statuses("the frames are written")
                        .parse(argv);
  if (!args) return kExitOk;
  const auto out = args->value("--out");
  if (!out) throw InputError("export-bag: --out DIR is required");
  const io::OutputRule rule = output_rule(*args, "--out " + *out);
  io::check_output_folder(*out, rule);
  const auto cfg = config::read_document<ReplayConfig>(config_document(*args));
  const bag::BagFrames frames(args->positional()[0], topics_of(*args), {.rgb = false, .mask = args->value("--mask-topic").has_value()});
  const io::OutputFolder folder(*out, rule);
  bag::export_frames(frames, *out, cfg.controller.depth_threshold_m);
  std::vector<long long> unmasked;
  for (std::size_t i = 0; frames.has_mask() && i < frames.size(); ++i) {
    if (!frames.masked(i)) unmasked.push_back(static_cast<long long>(i));
  }
  replay::write_no_mask_list(*out, unmasked);
  std::cerr << "lavender export-bag: " << frames.size() << " frame(s) in " << *out;
  if (!unmasked.empty()) std::cerr << ", " << unmasked.size() << " without a mask (" << replay::kNoMaskList << ")";
  if (frames.unpaired() > 0) std::cerr << ", " << frames.unpaired() << " without a depth image skipped";
  std::cerr << "\n";
  return kExitOk;
}

}  // namespace lavender::app
