// lavender train: trains the segmentation network on a dataset folder.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "args.h"
#include "commands.h"
#include "output.h"
#include "lavender/common/error.h"
#include "lavender/config/visit.h"
#include "lavender/nn/dataset.h"
#include "lavender/nn/train.h"

namespace lavender::app {
namespace {

// "0.9051", or "n/a" where the validation frames have no crop and the model found none.
std::string iou_text(double iou) {
  if (std::isnan(iou)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", iou);
  return text;
}

// A progress bar redrawn in place on a terminal; plain lines (one per tenth
// of an epoch and one per epoch) when stderr is a file or a CI log.
class ProgressPrinter {
 public:
  ProgressPrinter() : tty_(isatty(STDERR_FILENO) != 0) {}

  void operator()(const nn::TrainProgress& p) {
    char line[256];
    if (p.epoch_done) {
      std::snprintf(line, sizeof line, "epoch %d/%d  loss %.4f  val IoU %s  %.1f s", p.epoch, p.epochs,
                    p.epoch_loss, iou_text(p.val_iou).c_str(), p.seconds);
      std::cerr << (tty_ ? "\r\033[K" : "") << line << "\n";
      return;
    }
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = p.step * kWidth / p.steps;
      std::snprintf(line, sizeof line, "\r\033[Kepoch %d/%d [%s%s] %d/%d  loss %.4f  %.1f s", p.epoch, p.epochs,
                    std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), p.step, p.steps,
                    p.epoch_loss, p.seconds);
      std::cerr << line << std::flush;
    } else if (p.step * 10 / p.steps != (p.step - 1) * 10 / p.steps && p.step != p.steps) {
      std::snprintf(line, sizeof line, "epoch %d/%d step %d/%d  loss %.4f  %.1f s", p.epoch, p.epochs, p.step, p.steps,
                    p.epoch_loss, p.seconds);
      std::cerr << line << "\n";
    }
  }

 private:
  bool tty_;
};

}  // namespace

int cmd_train(const Argv& argv) {
  const auto args =
      ArgParser("train",
                "Trains the MobileNetV3 + LR-ASPP segmentation network on a dataset folder\n"
                "(NNNNNN_rgb.png + NNNNNN_mask.png, see include/lavender/nn/dataset.h), from scratch\n"
                "or, with --init, from the weights of a model of the same architecture (fine-tuning).\n"
                "Writes MODEL (the best epoch by validation IoU), MODEL.ckpt (the last epoch, for\n"
                "--resume) and MODEL.json, the model card (the dataset's command and seed from its\n"
                "dataset.json, parameters as used and the per-epoch history).")
          .option("--data", "DIR", "dataset folder (required)")
          .option("--out", "MODEL", "weights file to write (required)")
          .option("--arch", "large|small", "backbone (default large)")
          .option("--epochs", "N", "epochs (default 50)")
          .option("--lr", "X", "Adam learning rate (default 3e-4)")
          .option("--batch", "N", "images per step (default 16)")
          .option("--seed", "S", "seed of weights, split, shuffles and augmentations (default 1)")
          .option("--threads", "N", "torch threads (default 1; 2 is faster only on an idle machine)")
          .option("--config", "FILE", "YAML file of training parameters (keys as in MODEL.json's params)")
          .repeated("--set", "KEY=VALUE", "override one parameter, e.g. augment.hue=0.05")
          .option("--init", "MODEL", "start from these weights (same --arch and model.low_stride), not from --seed's")
          .flag("--resume", "continue from MODEL.ckpt if it exists")
          .flag(io::kReplaceFlag, "replace MODEL, MODEL.ckpt and MODEL.json where they exist (without it, or\n"
                                  "      --resume, an existing one is refused)")
          .exit_statuses("the model is written")
          .parse(argv);
  if (!args) return kExitOk;
  const auto data = args->value("--data");
  const auto out = args->value("--out");
  if (!data) throw InputError("lavender train: --data DIR is required");
  if (!out) throw InputError("lavender train: --out MODEL is required");

  config::Document doc = args->value("--config") ? config::load_file(*args->value("--config"), "config file")
                                                 : config::from_string("{}", "(defaults)");
  // The named options are overrides like --set, so one set of rules checks them.
  for (const auto& [option, key] : {std::pair{"--arch", "model.arch"}, {"--epochs", "epochs"}, {"--lr", "lr"},
                                    {"--batch", "batch"}, {"--seed", "seed"}, {"--threads", "threads"}}) {
    if (const auto v = args->value(option)) config::apply_override(doc, std::string(key) + "=" + *v, option);
  }
  config::apply_overrides(doc, args->values("--set"));
  const auto params = config::read_document<nn::TrainParams>(doc);

  nn::TrainOptions options;
  options.resume = args->flag("--resume");
  if (const auto init = args->value("--init")) {
    if (init->empty()) throw InputError("--init: must name a model file, got an empty string");
    options.init = *init;
  }
  // The same rule as an output folder's, for the three files it writes.
  nn::scan_dataset(*data);  // a bad folder is refused before anything is replaced
  const std::filesystem::path model_file = *out;
  if (std::filesystem::is_directory(model_file)) throw InputError(model_file.string() + ": is a folder, not a model file");
  io::claim_output_files({model_file, nn::checkpoint_path(model_file), model_file.string() + ".json"},
                         output_rule(*args, "--out " + *out, true));
  ProgressPrinter printer;
  const nn::TrainResult r = nn::train(*data, *out, params, options, std::ref(printer));
  std::cout << "trained " << params.model.arch << " on " << r.train_frames << " frames (" << r.val_frames
            << " held out); best epoch " << r.best_epoch << ", validation IoU " << iou_text(r.best_val_iou)
            << (std::isnan(r.best_val_iou) ? " (no crop in the validation frames, and none found)" : "") << "\n"
            << "wrote " << *out << ", " << nn::checkpoint_path(*out).string() << ", " << *out << ".json\n";
  return kExitOk;
}

}  // namespace lavender::app
