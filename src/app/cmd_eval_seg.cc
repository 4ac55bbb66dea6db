// lavender eval-seg: scores a segmentation model on a dataset folder.
#include <iostream>

#include "args.h"
#include "commands.h"
#include "output.h"
#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/nn/eval.h"

namespace lavender::app {

int cmd_eval_seg(const Argv& argv) {
  const auto args =
      ArgParser("eval-seg",
                "Scores a segmentation model on a dataset folder: IoU, precision and recall of\n"
                "the crop class, pooled over all pixels, overall and per condition of index.jsonl.")
          .option("--model", "MODEL", "weights file written by lavender train (required)")
          .option("--data", "DIR", "dataset folder (required)")
          .option("--out", "DIR", "write report.txt and side-by-side pictures (RGB | truth | prediction) there")
          .option("--pictures", "N", "number of pictures with --out (default 6)")
          .option("--threads", "N", "torch threads (default 1)")
          .flag(io::kReplaceFlag, kReplaceHelp)
          .parse(argv);
  if (!args) return kExitOk;
  const auto model_file = args->value("--model");
  const auto data_dir = args->value("--data");
  if (!model_file) throw InputError("lavender eval-seg: --model MODEL is required");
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
  const nn::SegmentationModel model = nn::SegmentationModel::load(*model_file);
  const nn::Dataset data = nn::scan_dataset(*data_dir);
  nn::set_threads(threads);

  nn::EvalOptions options;
  options.pictures = pictures;
  std::optional<io::OutputFolder> folder;
  if (rule) {
    options.pictures_dir = *args->value("--out");
    folder.emplace(options.pictures_dir, *rule);
  }
  const nn::EvalReport report = nn::evaluate(model, data, options);
  const std::string table = "model " + *model_file + " (" + model.config().arch + ") on " + *data_dir + "\n" +
                            nn::format_report(report);
  std::cout << table;
  if (!options.pictures_dir.empty()) io::write_file_atomic(options.pictures_dir / "report.txt", table);
  return kExitOk;
}

}  // namespace lavender::app
