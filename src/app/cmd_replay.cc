// lavender replay DIR: segmentation and the controller on recorded frames,
// one JSON object per frame on standard output.
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/config/visit.h"
#include "lavender/control/controller.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/perception/params.h"
#include "lavender/replay/overlay.h"
#include "lavender/replay/recording.h"
#include "segmenters.h"

namespace lavender::app {
namespace {

struct ReplayConfig {
  control::ControllerParams controller;
  perception::PerceptionParams perception;
  template <class V>
  void visit(V& v) {
    v("controller", controller);
    v("perception", perception);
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
  return j;
}

}  // namespace

int cmd_replay(const Argv& argv) {
  const auto args = ArgParser("replay", "Runs segmentation and the histogram controller on a folder of recorded\n"
                                        "frames (NNNNNN_rgb.png, NNNNNN_depth.png in 16-bit mm, NNNNNN_mask.png)\n"
                                        "in index order, printing one JSON object per frame.")
                        .positional("DIR", "folder of recorded frames")
                        .option("--segmenter", "mask|colour|nn", "how masks are made (default: perception.segmenter, nn)")
                        .option("--config", "FILE", "YAML file with controller: and perception: sections")
                        .repeated("--set", "KEY=VALUE", "override one key, e.g. controller.window=5")
                        .option("--overlay", "DIR", "write a picture of each frame's decision there")
                        .parse(argv);
  if (!args) return kExitOk;

  config::Document doc = args->value("--config") ? config::load_file(*args->value("--config"), "config file")
                                                 : config::from_string("{}", "(defaults)");
  if (const auto s = args->value("--segmenter")) config::apply_override(doc, "perception.segmenter=" + *s);
  config::apply_overrides(doc, args->values("--set"));
  const auto cfg = config::read_document<ReplayConfig>(doc);
  if (cfg.perception.segmenter == "oracle") {
    throw InputError("perception.segmenter: oracle needs rendered labels; for recorded masks use mask");
  }

  const replay::RecordingNeeds needs{.rgb = cfg.perception.segmenter != "mask",
                                     .mask = cfg.perception.segmenter == "mask"};
  const auto frames = replay::scan_recording(args->positional()[0], needs);
  const int w = cfg.perception.width, h = cfg.perception.height;
  // Every frame is read once before any output, so bad input fails before work starts.
  for (const auto& f : frames) replay::load_frame(f, needs, w, h);

  auto segmenter = make_segmenter(cfg.perception);
  control::RowController controller(cfg.controller);
  const auto overlay_dir = args->value("--overlay");
  if (overlay_dir) io::create_output_folder(*overlay_dir, "--overlay " + *overlay_dir);
  for (const auto& f : frames) {
    const perception::Frame frame = replay::load_frame(f, needs, w, h);
    const cv::Mat mask = segmenter->segment(frame);
    const control::Decision decision = controller.step(mask, frame.depth_m);
    std::cout << frame_json(f.index, decision).dump() << "\n";
    if (overlay_dir) {
      char name[32];
      std::snprintf(name, sizeof name, "%06lld_overlay.png", f.index);
      io::write_bgr(std::filesystem::path(*overlay_dir) / name,
                    replay::draw_decision(frame.rgb, mask, decision, cfg.controller));
    }
  }
  std::cout.flush();
  return kExitOk;
}

}  // namespace lavender::app
