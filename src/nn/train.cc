#include "lavender/nn/train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "lavender/common/error.h"
#include "lavender/common/rng.h"
#include "lavender/io/files.h"
#include "lavender/nn/dataset.h"
#include "lavender/nn/eval.h"
#include "net.h"

namespace lavender::nn {
namespace fs = std::filesystem;

namespace {

constexpr const char* kCheckpointFormat = "lavender-checkpoint-v1";

void shuffle(std::vector<int>& v, Rng& rng) {
  for (int i = static_cast<int>(v.size()) - 1; i > 0; --i) std::swap(v[i], v[rng.uniform_int(0, i)]);
}

struct Split {
  std::vector<int> train, val;
};

// A seeded shuffle picks the validation frames; both lists stay in id order.
Split split_frames(int n, double val_fraction, std::uint64_t seed) {
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  Rng rng = Rng(seed).stream("split");
  shuffle(order, rng);
  const int n_val = std::clamp(static_cast<int>(std::lround(n * val_fraction)), 1, n - 1);
  Split s;
  s.val.assign(order.begin(), order.begin() + n_val);
  s.train.assign(order.begin() + n_val, order.end());
  std::sort(s.val.begin(), s.val.end());
  std::sort(s.train.begin(), s.train.end());
  return s;
}

torch::Tensor to_target(const std::vector<const cv::Mat*>& masks) {
  const int h = masks.front()->rows, w = masks.front()->cols;
  torch::Tensor t = torch::empty({static_cast<int64_t>(masks.size()), 1, h, w}, torch::kUInt8);
  for (std::size_t i = 0; i < masks.size(); ++i) {
    std::uint8_t* dst = t[static_cast<int64_t>(i)].data_ptr<std::uint8_t>();
    for (int r = 0; r < h; ++r) std::memcpy(dst + static_cast<std::size_t>(r) * w, masks[i]->ptr(r), w);
  }
  return t.to(torch::kFloat);
}

// Pooled IoU over the validation frames, as lavender eval-seg scores it: a
// split with no crop at all that the model also finds empty has none (NaN).
double validate(const SegmentationModel& model, const std::vector<LoadedFrame>& frames, const std::vector<int>& val) {
  PixelCounts counts;
  for (int i : val) counts.add(frames[i].mask, model.predict_mask(frames[i].rgb));
  return counts.iou();
}

// An epoch with an IoU beats one without (n/a), and a higher IoU a lower one.
bool better_epoch(const TrainResult& so_far, double iou) {
  if (so_far.best_epoch == 0) return true;
  if (std::isnan(iou)) return false;
  return std::isnan(so_far.best_val_iou) || iou > so_far.best_val_iou;
}

double iou_or_nan(const nlohmann::json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

// The parameters that must match to resume (epochs may grow, threads
// change), and the --init weights if any, so that the card still names them.
nlohmann::json resumable(const TrainParams& p, const TrainOptions& o) {
  nlohmann::json j = config::to_json(p);
  j.erase("epochs");
  j.erase("threads");
  if (!o.init.empty()) j["init"] = o.init.string();
  return j;
}

// Fine-tuning starts from another model's weights: only the very network
// being trained can give them.
SegmentationModel initial_model(const fs::path& init, const ModelConfig& want) {
  SegmentationModel m = SegmentationModel::load(init);
  const ModelConfig& got = m.config();
  if (got.arch != want.arch || got.low_stride != want.low_stride) {
    throw InputError(init.string() + ": --init: is a '" + got.arch + "' model with low_stride " +
                     std::to_string(got.low_stride) + ", not the '" + want.arch + "' with low_stride " +
                     std::to_string(want.low_stride) + " being trained; start from a model of the same architecture");
  }
  return m;
}

nlohmann::json history_json(const std::vector<EpochRecord>& history) {
  nlohmann::json h = nlohmann::json::array();
  for (const auto& e : history) h.push_back({{"epoch", e.epoch}, {"train_loss", e.train_loss}, {"val_iou", e.val_iou}});
  return h;
}

struct Checkpoint {
  int epoch = 0;
  TrainResult result;
};

void save_checkpoint(const fs::path& file, const SegmentationModel& model, torch::optim::Adam& optimizer,
                     const TrainParams& params, const TrainOptions& options, const Checkpoint& c) {
  torch::serialize::OutputArchive archive, model_archive, optimizer_archive;
  archive.write("format", c10::IValue(std::string(kCheckpointFormat)));
  archive.write("params", c10::IValue(resumable(params, options).dump()));
  archive.write("epoch", c10::IValue(static_cast<int64_t>(c.epoch)));
  archive.write("best_epoch", c10::IValue(static_cast<int64_t>(c.result.best_epoch)));
  archive.write("best_val_iou", c10::IValue(c.result.best_val_iou));
  archive.write("history", c10::IValue(history_json(c.result.history).dump()));
  model.impl().net->save(model_archive);
  archive.write("model", model_archive);
  optimizer.save(optimizer_archive);
  archive.write("optimizer", optimizer_archive);
  save_archive(archive, file);
}

Checkpoint load_checkpoint(const fs::path& file, SegmentationModel& model, torch::optim::Adam& optimizer,
                           const TrainParams& params, const TrainOptions& options) {
  const std::string name = file.string();
  torch::serialize::InputArchive archive, model_archive, optimizer_archive;
  load_archive(archive, file, "checkpoint");
  c10::IValue format, saved_params, epoch, best_epoch, best_iou, history;
  if (!archive.try_read("format", format) || !format.isString() || format.toStringRef() != kCheckpointFormat ||
      !archive.try_read("params", saved_params) || !saved_params.isString() || !archive.try_read("epoch", epoch) ||
      !epoch.isInt() || !archive.try_read("best_epoch", best_epoch) || !best_epoch.isInt() ||
      !archive.try_read("best_val_iou", best_iou) || !best_iou.isDouble() || !archive.try_read("history", history) ||
      !history.isString() || !archive.try_read("model", model_archive) ||
      !archive.try_read("optimizer", optimizer_archive)) {
    throw InputError(name + ": not a lavender training checkpoint");
  }
  if (saved_params.toStringRef() != resumable(params, options).dump()) {
    throw InputError(name + ": was written with other training parameters or --init (" + saved_params.toStringRef() +
                     "); resume with the same ones, or start afresh without --resume");
  }
  try {
    model.impl().net->load(model_archive);
    optimizer.load(optimizer_archive);
  } catch (const std::exception&) {
    throw InputError(name + ": model or optimizer state does not match");
  }
  Checkpoint c;
  c.epoch = static_cast<int>(epoch.toInt());
  c.result.best_epoch = static_cast<int>(best_epoch.toInt());
  c.result.best_val_iou = best_iou.toDouble();
  try {
    for (const auto& e : nlohmann::json::parse(history.toStringRef())) {
      c.result.history.push_back({e.at("epoch").get<int>(), e.at("train_loss").get<double>(), iou_or_nan(e.at("val_iou"))});
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name + ": history: not the list a checkpoint holds (" + e.what() + ")");
  }
  return c;
}

// The model card. The data is named by how it was made (the command and seed
// of lavender dataset, from its dataset.json), never by where it lay: a path
// of the training machine tells nobody else anything. The --init weights are
// named as given (a repository path such as assets/models/lavender_small.pt).
void write_log(const fs::path& out_model, const Dataset& data, const TrainParams& params, const TrainOptions& options,
               const TrainResult& r) {
  const auto or_null = [](const auto& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json j = {{"dataset", {{"command", or_null(data.command)}, {"seed", or_null(data.seed)}}},
                      {"init", options.init.empty() ? nlohmann::json() : nlohmann::json(options.init.string())},
                      {"params", config::to_json(params)},
                      {"train_frames", r.train_frames},
                      {"val_frames", r.val_frames},
                      {"best_epoch", r.best_epoch},
                      {"best_val_iou", r.best_val_iou},
                      {"history", history_json(r.history)}};
  io::write_file_atomic(out_model.string() + ".json", j.dump(2) + "\n");
}

}  // namespace

fs::path checkpoint_path(const fs::path& out_model) { return out_model.string() + ".ckpt"; }

TrainResult train(const fs::path& data_dir, const fs::path& out_model, const TrainParams& params,
                  const TrainOptions& options, const ProgressFn& progress) {
  if (std::error_code ec; fs::is_directory(out_model, ec)) {
    throw InputError(out_model.string() + ": is a folder, not a model file");
  }
  const Dataset data = scan_dataset(data_dir);
  const int n = static_cast<int>(data.frames.size());
  if (n < 2) throw InputError(data_dir.string() + ": training needs at least 2 frames (one held out), found 1");
  // All frames in memory: 224 x 224 RGB + mask is 0.2 MB a frame.
  std::vector<LoadedFrame> frames;
  frames.reserve(n);
  for (const auto& f : data.frames) frames.push_back(load_frame(f, params.input_size));
  const Split split = split_frames(n, params.val_fraction, params.seed);

  set_threads(params.threads);
  SegmentationModel model =
      options.init.empty() ? SegmentationModel(params.model, params.seed) : initial_model(options.init, params.model);
  torch::optim::Adam optimizer(model.impl().net->parameters(), torch::optim::AdamOptions(params.lr));

  Checkpoint state;
  const fs::path ckpt = checkpoint_path(out_model);
  if (std::error_code ec; options.resume && fs::exists(ckpt, ec)) state = load_checkpoint(ckpt, model, optimizer, params, options);
  // Only now, with the data read: bad input leaves nothing behind.
  if (out_model.has_parent_path()) io::create_output_folder(out_model.parent_path(), out_model.parent_path().string());

  TrainResult& result = state.result;
  result.train_frames = static_cast<int>(split.train.size());
  result.val_frames = static_cast<int>(split.val.size());
  const int steps = (result.train_frames + params.batch - 1) / params.batch;

  for (int epoch = state.epoch + 1; epoch <= params.epochs; ++epoch) {
    const auto start = std::chrono::steady_clock::now();
    // Each epoch's shuffle and augmentations come from its own stream, so a
    // resumed run draws exactly what an uninterrupted one would have.
    Rng rng = Rng(params.seed).stream("epoch " + std::to_string(epoch));
    std::vector<int> order = split.train;
    shuffle(order, rng);
    model.impl().prepare_training();
    TrainProgress p;
    p.epoch = epoch, p.epochs = params.epochs, p.steps = steps;
    double loss_sum = 0;
    for (int step = 0; step < steps; ++step) {
      const int begin = step * params.batch;
      const int end = std::min(begin + params.batch, static_cast<int>(order.size()));
      std::vector<cv::Mat> rgb, mask;
      for (int k = begin; k < end; ++k) {
        rgb.push_back(frames[order[k]].rgb.clone());
        mask.push_back(frames[order[k]].mask.clone());
        augment(rgb.back(), mask.back(), params.augment, rng);
      }
      std::vector<const cv::Mat*> rgb_ptr, mask_ptr;
      for (std::size_t k = 0; k < rgb.size(); ++k) rgb_ptr.push_back(&rgb[k]), mask_ptr.push_back(&mask[k]);
      const torch::Tensor input = to_input(rgb_ptr), target = to_target(mask_ptr);

      const torch::Tensor logits = model.impl().net->forward(input);
      torch::Tensor loss = torch::binary_cross_entropy_with_logits(logits, target);
      if (params.dice_weight > 0) {
        const torch::Tensor prob = torch::sigmoid(logits);
        const torch::Tensor dice = (2 * (prob * target).sum() + 1) / (prob.sum() + target.sum() + 1);
        loss = loss + params.dice_weight * (1 - dice);
      }
      optimizer.zero_grad();
      loss.backward();
      optimizer.step();

      const double value = loss.item<double>();
      if (!std::isfinite(value)) throw std::runtime_error("training diverged: loss " + std::to_string(value) + " at epoch " + std::to_string(epoch));
      result.step_losses.push_back(value);
      loss_sum += value;
      p.step = step + 1, p.loss = value, p.epoch_loss = loss_sum / (step + 1);
      p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (progress) progress(p);
    }

    const double iou = validate(model, frames, split.val);
    result.history.push_back({epoch, p.epoch_loss, iou});
    if (better_epoch(result, iou)) {
      result.best_val_iou = iou;
      result.best_epoch = epoch;
      model.save(out_model);
    }
    state.epoch = epoch;
    save_checkpoint(ckpt, model, optimizer, params, options, state);
    write_log(out_model, data, params, options, result);
    p.epoch_done = true, p.val_iou = iou;
    p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (progress) progress(p);
  }
  return result;
}

}  // namespace lavender::nn
