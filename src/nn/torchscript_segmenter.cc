#include "lavender/nn/torchscript_segmenter.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <torch/csrc/jit/runtime/graph_executor.h>
#include <torch/script.h>

#include "archive_check.h"
#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/nn/model.h"

namespace lavender::nn {
namespace {

std::string shape_of(c10::IntArrayRef sizes) {
  std::ostringstream out;
  out << '(';
  for (std::size_t i = 0; i < sizes.size(); ++i) out << (i ? ", " : "") << sizes[i];
  out << (sizes.size() == 1 ? ",)" : ")");
  return out.str();
}

// Torch's messages from the TorchScript interpreter carry the script's
// traceback; the last line says what went wrong.
std::string torch_reason(const std::exception& e) {
  const auto* c10_error = dynamic_cast<const c10::Error*>(&e);
  std::string text = c10_error ? c10_error->what_without_backtrace() : e.what();
  std::istringstream lines(text);
  std::string last;
  for (std::string line; std::getline(lines, line);) {
    if (line.find_first_not_of(" \t") != std::string::npos) last = line.substr(line.find_first_not_of(" \t"));
  }
  return last.empty() ? "no message" : last;
}

// Inference as written: the profiling executor would re-optimise the graph
// after its first runs, and a frame's mask should not depend on how many
// frames came before it.
struct Inference {
  c10::InferenceMode inference;
  torch::jit::GraphOptimizerEnabledGuard as_written{false};
};

// An output that is no tensor: what it is instead.
struct NotATensor : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace

struct TorchScriptSegmenter::Impl {
  std::string file;
  perception::TorchScriptParams params;
  cv::Size input;
  torch::jit::Module module;
  int channels = 0;              // the output's C
  // Compared in the output's float32, as torch compares a tensor with a
  // number: probability t, logit ln(t / (1 - t)).
  float threshold = 0.5f;
  // The input value of each byte, per tensor channel: (v / 255 - mean) / std.
  std::array<std::array<float, 256>, 3> value{};

  [[noreturn]] void refuse(const std::string& key, const std::string& what) const {
    throw InputError("perception.torchscript." + key + ": " + file + ": " + what);
  }

  std::string input_text() const {
    return "a float32 tensor (1, 3, " + std::to_string(input.height) + ", " + std::to_string(input.width) + ")";
  }

  void load() {
    try {
      io::check_input_file(file, "TorchScript model file");
    } catch (const InputError& e) {
      throw InputError(std::string("perception.torchscript.model: ") + e.what());
    }
    // torch does not check the records' CRC-32s: a damaged record can crash it.
    try {
      check_archive_integrity(io::read_file(file), file, "torch.jit.save");
    } catch (const InputError& e) {
      refuse("model", std::string("expected a TorchScript model (torch.jit.save's zip archive), got ") + e.what());
    }
    try {
      module = torch::jit::load(file, torch::kCPU);
    } catch (const std::exception& e) {
      refuse("model", "expected a TorchScript model (torch.jit.save), got a file torch cannot load: " + torch_reason(e));
    }
    if (!module.find_method("forward")) {
      refuse("model", "expected a module with a forward method, got one without (weights of lavender train are "
                      "perception.segmenter: nn's)");
    }
    module.eval();
  }

  torch::Tensor run(const torch::Tensor& x) {
    const Inference guard;
    const c10::IValue out = module.forward({x});
    if (out.isTensor()) return out.toTensor();
    if (out.isGenericDict()) {
      const auto dict = out.toGenericDict();
      const auto it = dict.find(c10::IValue(std::string("out")));
      if (it != dict.end() && it->value().isTensor()) return it->value().toTensor();
      throw NotATensor("a dict without a tensor under \"out\"");
    }
    throw NotATensor(std::string("a ") + out.tagKind());
  }

  std::string expected_output() const {
    const std::string size = std::to_string(input.height) + ", " + std::to_string(input.width);
    return params.output == "logits" ? "(1, C, " + size + ") with C >= 2 and crop_class < C"
                                     : "(1, 1, " + size + ")";
  }

  // Refuses an output that does not fit the settings.
  void check_output(const torch::Tensor& y) const {
    const std::string got = "got " + shape_of(y.sizes());
    if (y.dim() != 4 || y.size(0) != 1 || y.size(2) != input.height || y.size(3) != input.width) {
      refuse("output", "expected an output of shape " + expected_output() + ", " + got +
                           (y.dim() == 4 && y.size(0) == 1 ? " (upsample to the input's size inside the model)" : ""));
    }
    if (!y.is_floating_point()) {
      refuse("output", "expected a floating-point output, got " + std::string(c10::toString(y.scalar_type())));
    }
    const auto c = y.size(1);
    if (params.output == "logits" && c < 2) {
      refuse("output", "expected class logits " + expected_output() + ", " + got +
                           ": one channel is output probability or logit");
    }
    if (params.output == "logits" && params.crop_class >= c) {
      refuse("crop_class", "expected a class of the output's " + std::to_string(c) + " (0 to " + std::to_string(c - 1) +
                               "), got " + std::to_string(params.crop_class));
    }
    if (params.output != "logits" && c != 1) {
      refuse("output", "expected one channel for output " + params.output + ", " + expected_output() + ", " + got +
                           ": class scores are output logits");
    }
  }

  // One forward on zeros: the model takes the input and gives what the
  // settings say, before any frame.
  void check_contract() {
    torch::Tensor y;
    try {
      y = run(torch::zeros({1, 3, input.height, input.width}));
    } catch (const NotATensor& e) {
      refuse("output", "expected a tensor " + expected_output() + " or a dict with one under \"out\", got " + e.what());
    } catch (const std::exception& e) {
      refuse("model", "expected forward() to take " + input_text() + " (perception.torchscript.width, height), but it "
                      "raised: " + torch_reason(e));
    }
    check_output(y);
    channels = static_cast<int>(y.size(1));
  }

  torch::Tensor tensor_of(const cv::Mat& rgb) const {
    torch::Tensor x = torch::empty({1, 3, rgb.rows, rgb.cols}, torch::kFloat);
    float* planes = x.data_ptr<float>();
    const std::size_t plane = static_cast<std::size_t>(rgb.rows) * rgb.cols;
    const bool bgr = params.channels == "bgr";
    for (int r = 0; r < rgb.rows; ++r) {
      const std::uint8_t* px = rgb.ptr<std::uint8_t>(r);
      const std::size_t at = static_cast<std::size_t>(r) * rgb.cols;
      for (int c = 0; c < rgb.cols; ++c, px += 3) {
        for (int k = 0; k < 3; ++k) planes[k * plane + at + c] = value[k][px[bgr ? 2 - k : k]];
      }
    }
    return x;
  }

  cv::Mat mask_of(const torch::Tensor& y) const {
    const torch::Tensor scores = y.to(torch::kFloat).contiguous();
    const float* s = scores.data_ptr<float>();
    const std::size_t plane = static_cast<std::size_t>(input.height) * input.width;
    cv::Mat mask(input, CV_8U);
    auto* m = mask.ptr<std::uint8_t>(0);
    for (std::size_t i = 0; i < plane; ++i) {
      if (channels == 1) {
        m[i] = s[i] > threshold ? 1 : 0;
      } else {
        int best = 0;  // the first of equal scores, as torch.argmax
        for (int k = 1; k < channels; ++k) {
          if (s[k * plane + i] > s[best * plane + i]) best = k;
        }
        m[i] = best == params.crop_class ? 1 : 0;
      }
    }
    return mask;
  }
};

TorchScriptSegmenter::TorchScriptSegmenter(const perception::TorchScriptParams& params, cv::Size input, int threads)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.file = params.model;
  m.params = params;
  m.input = input;
  m.threshold = static_cast<float>(params.output == "logit" ? std::log(params.threshold / (1.0 - params.threshold))
                                                             : params.threshold);
  for (int k = 0; k < 3; ++k) {
    for (int v = 0; v < 256; ++v) m.value[k][v] = static_cast<float>((v / 255.0 - params.mean[k]) / params.std[k]);
  }
  set_threads(threads);
  m.load();
  m.check_contract();
}

TorchScriptSegmenter::~TorchScriptSegmenter() = default;

cv::Size TorchScriptSegmenter::input_size() const { return impl_->input; }
int TorchScriptSegmenter::output_channels() const { return impl_->channels; }

cv::Mat TorchScriptSegmenter::segment(const perception::Frame& frame) {
  if (frame.rgb.empty() || frame.rgb.type() != CV_8UC3) {
    throw std::invalid_argument("torchscript segmenter: needs the frame's RGB image (CV_8UC3)");
  }
  Impl& m = *impl_;
  cv::Mat rgb = frame.rgb;
  if (rgb.size() != m.input) cv::resize(frame.rgb, rgb, m.input, 0, 0, cv::INTER_LINEAR);
  torch::Tensor y;
  try {
    y = m.run(m.tensor_of(rgb));
  } catch (const std::exception& e) {
    throw std::runtime_error("torchscript segmenter: " + m.file + ": forward failed on a frame: " + torch_reason(e));
  }
  if (y.dim() != 4 || y.size(0) != 1 || y.size(1) != m.channels || y.size(2) != m.input.height ||
      y.size(3) != m.input.width || !y.is_floating_point()) {
    throw std::runtime_error("torchscript segmenter: " + m.file + ": the output changed to " + shape_of(y.sizes()) +
                             " from the contract check's " + m.expected_output());
  }
  cv::Mat mask = m.mask_of(y);
  if (mask.size() != frame.rgb.size()) cv::resize(mask, mask, frame.rgb.size(), 0, 0, cv::INTER_NEAREST);
  return mask;
}

}  // namespace lavender::nn
