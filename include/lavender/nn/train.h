// Training the segmentation network from a dataset folder (dataset.h), from
// scratch or from another model's weights (fine-tuning): Adam, binary cross-entropy on the logits (plus optional Dice), the
// paper's augmentations, a held-out validation split scored by IoU after
// every epoch, and a checkpoint after every epoch that --resume continues
// from. A run is a function of (data, params): the split, the shuffles, the
// augmentations and the initial weights (unless given) all draw from `seed`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "lavender/config/visit.h"
#include "lavender/nn/augment.h"
#include "lavender/nn/model.h"

namespace lavender::nn {

struct TrainParams {
  ModelConfig model;
  int epochs = 50;            // the paper's
  double lr = 3e-4;           // Adam's learning rate (the paper's)
  int batch = 16;             // images per step
  std::uint64_t seed = 1;     // initial weights, split, shuffles, augmentations
  double val_fraction = 0.1;  // share of frames held out for validation (at least one frame)
  double dice_weight = 0.0;   // loss = BCE + dice_weight * (1 - soft Dice)
  int input_size = 224;       // frames are resized to this square size
  // torch intra-op threads. 1 by default: on a shared machine (CI, several
  // runs at once) two OpenMP threads spin-wait for each other and run up to
  // 30x slower; on an idle 2-core machine 2 is faster, so ask for it there.
  int threads = 1;
  AugmentParams augment;

  template <class V>
  void visit(V& v) {
    v("model", model);
    v("epochs", epochs, config::int_at_least(1));
    v("lr", lr, config::positive());
    v("batch", batch, config::int_at_least(1));
    v("seed", seed);
    v("val_fraction", val_fraction, config::in_open_range(0, 1));
    v("dice_weight", dice_weight, config::non_negative());
    v("input_size", input_size, config::int_at_least(32));
    v("threads", threads, config::int_at_least(1));
    v("augment", augment);
  }
};

// Reported after every step and at the end of every epoch.
struct TrainProgress {
  int epoch = 0;            // 1-based
  int epochs = 0;
  int step = 0;             // 1-based within the epoch
  int steps = 0;            // steps per epoch
  double loss = 0;          // this step's loss
  double epoch_loss = 0;    // mean loss of the epoch so far
  bool epoch_done = false;  // true once per epoch, after validation
  double val_iou = 0;       // valid when epoch_done
  double seconds = 0;       // wall time of the epoch so far (reporting only, never a decision)
};
using ProgressFn = std::function<void(const TrainProgress&)>;

struct EpochRecord {
  int epoch = 0;
  double train_loss = 0;
  double val_iou = 0;
};

struct TrainResult {
  std::vector<EpochRecord> history;  // every epoch, resumed ones included
  std::vector<double> step_losses;   // the steps run by this call
  double best_val_iou = 0;
  int best_epoch = 0;
  int train_frames = 0, val_frames = 0;
};

struct TrainOptions {
  // Continue from `<out_model>.ckpt` if it exists (its params must match).
  bool resume = false;
  // Start from these weights instead of `seed`'s (fine-tuning). The model
  // must have params.model's arch and low_stride; named in the model card.
  std::filesystem::path init;
};

// Trains and writes `out_model` (the weights of the epoch with the best
// validation IoU), `<out_model>.ckpt` (the last epoch, with the optimizer's
// state, for resuming) and `<out_model>.json`, the model card: the dataset's
// command and seed (from its dataset.json; null for a folder without one),
// the init weights (or null), params as used and the history. Throws
// InputError for a bad dataset, an output that cannot be written, a
// checkpoint that does not match, or init weights of another architecture.
TrainResult train(const std::filesystem::path& data_dir, const std::filesystem::path& out_model,
                  const TrainParams& params, const TrainOptions& options = {},
                  const ProgressFn& progress = {});

std::filesystem::path checkpoint_path(const std::filesystem::path& out_model);

}  // namespace lavender::nn
