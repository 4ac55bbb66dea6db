// lavender eval-seg: scores a segmentation model (the network, a
// TorchScript model, or the colour baseline) on a dataset folder.
#include <iostream>
#include <memory>

#include "args.h"
#include "commands.h"
#include "output.h"
#include "lavender/common/error.h"
#include "lavender/config/visit.h"
#include "lavender/io/files.h"
#include "lavender/nn/eval.h"
#include "lavender/external/params.h"
#include "lavender/nn/segmenters.h"
#include "lavender/perception/params.h"

namespace lavender::app {
namespace {

// What --set may change: the segmenter's keys (perception.torchscript.*,
// perception.colour.*).
struct EvalConfig {
  perception::PerceptionParams perception;
  template <class V>
  void visit(V& v) {
    v("perception", perception);
  }
};

// The torchscript, colour or external segmenter from --segmenter, --model and --set,
// checked (the model loaded and its contract checked) before any work.
std::unique_ptr<perception::Segmenter> other_segmenter(const Args& args, const std::string& segmenter) {
  config::Document doc = config::from_string("{}", "(defaults)");
  config::apply_override(doc, "perception.segmenter=" + segmenter, "--segmenter");
  if (const auto model = args.value("--model")) {
    if (segmenter != "torchscript") throw InputError("--model: only for --segmenter nn or torchscript, not " + segmenter);
    config::apply_override(doc, "perception.torchscript.model=" + *model, "--model");
  }
  config::apply_overrides(doc, args.values("--set"));
  perception::PerceptionParams params = config::read_document<EvalConfig>(doc).perception;
  if (segmenter == "external") {
    if (!params.external) throw InputError("--set: perception.external.command must name the segmenter's program");
    if (!external::allowed(args.flag("--allow-external"))) {
      throw InputError("perception.external.command: starts " + config::describe(params.external->command) + "; " +
                       external::kNotAllowed);
    }
    external::find_command(*params.external, "--set perception.external.command", ".", ".");
  }
  return nn::make_segmenter(params);
}

}  // namespace

int cmd_eval_seg(const Argv& argv) {
  const auto args =
      ArgParser("eval-seg",
                "Scores a segmentation model on a dataset folder: IoU, precision and recall of\n"
                "the crop class, pooled over all pixels, overall and per condition of index.jsonl.")
          .option("--segmenter", "nn|torchscript|colour|external", "what makes the masks (default nn; external: a process\n"
                  "      of yours, --set 'perception.external={command: [...]}', docs/external.md)")
          .option("--model", "MODEL",
                  "nn: weights file written by lavender train; torchscript: a TorchScript file\n"
                  "      (perception.torchscript.model); required for both")
          .repeated("--set", "KEY=VALUE",
                    "a perception key for torchscript, colour or external, e.g. perception.torchscript.output=probability")
          .flag("--allow-external", "let --segmenter external start its program (or LAVENDER_ALLOW_EXTERNAL=1)")
          .option("--data", "DIR", "dataset folder (required)")
          .option("--out", "DIR", "write report.txt and side-by-side pictures (RGB | truth | prediction) there")
          .option("--pictures", "N", "number of pictures with --out (default 6)")
          .option("--threads", "N", "torch threads (default 1)")
          .flag(io::kReplaceFlag, kReplaceHelp)
          .exit_statuses("the scores are printed")
          .parse(argv);
  if (!args) return kExitOk;
  const std::string segmenter = args->value_or("--segmenter", "nn");
  if (segmenter != "nn" && segmenter != "torchscript" && segmenter != "colour" && segmenter != "external") {
    throw InputError("--segmenter: must be one of nn, torchscript, colour, external, got " + segmenter);
  }
  const auto model_file = args->value("--model");
  const auto data_dir = args->value("--data");
  if (!model_file && segmenter != "colour" && segmenter != "external") {
    throw InputError("lavender eval-seg: --model MODEL is required for --segmenter " + segmenter);
  }
  if (segmenter == "nn" && !args->values("--set").empty()) {
    throw InputError("--set: only for --segmenter torchscript or colour (the network's settings are in its file)");
  }
  if (!data_dir) throw InputError("lavender eval-seg: --data DIR is required");
  const int threads = args->int_value_or("--threads", 1);
  const int pictures = args->int_value_or("--pictures", 6);
  if (threads < 1) throw InputError("--threads: must be >= 1, got " + std::to_string(threads));
  if (pictures < 0) throw InputError("--pictures: must be >= 0, got " + std::to_string(pictures));

  // Everything is checked before any work starts.
  std::optional<io::OutputRule> rule;
  if (const auto out = args->value("--out")) {
    rule = output_rule(*args, "--out " + *out);
    io::check_output_folder(*out, *rule);
  }
  std::optional<nn::SegmentationModel> model;
  std::unique_ptr<perception::Segmenter> other;
  if (segmenter == "nn") {
    model.emplace(nn::SegmentationModel::load(*model_file));
  } else {
    other = other_segmenter(*args, segmenter);
  }
  const nn::Dataset data = nn::scan_dataset(*data_dir);
  nn::set_threads(threads);

  nn::EvalOptions options;
  options.pictures = pictures;
  std::optional<io::OutputFolder> folder;
  if (rule) {
    options.pictures_dir = *args->value("--out");
    folder.emplace(options.pictures_dir, *rule);
  }
  const nn::EvalReport report = model ? nn::evaluate(*model, data, options) : nn::evaluate(*other, data, options);
  const std::string what = model         ? "model " + *model_file + " (" + model->config().arch + ")"
                           : model_file  ? "torchscript model " + *model_file
                                         : segmenter + " segmenter";
  const std::string table = what + " on " + *data_dir + "\n" + nn::format_report(report);
  std::cout << table;
  if (!options.pictures_dir.empty()) io::write_file_atomic(options.pictures_dir / "report.txt", table);
  return kExitOk;
}

}  // namespace lavender::app
