#include "lavender/nn/model.h"

#include <malloc.h>

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <system_error>

#include <ATen/EmptyTensor.h>
#include <c10/core/CPUAllocator.h>
#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"
#include "archive_check.h"
#include "lavender/io/files.h"
#include "net.h"

// Torch's switch that runs its XNNPACK operators on the calling thread
// (caffe2/utils/threadpool/pthreadpool-cpp.h in torch's tree: exported by
// libtorch_cpu, not installed by Debian). Thread-local.
namespace caffe2 {
class _NoPThreadPoolGuard {
 public:
  static bool is_enabled();
  static void set_enabled(bool enabled);
};
}  // namespace caffe2

namespace lavender::nn {
namespace detail {
namespace {

// Without autograd (inference) the left operand is a fresh buffer that
// nothing else reads: updating it in place keeps XNNPACK's padded memory for
// the next convolution, which would otherwise copy its input.
torch::Tensor plus(torch::Tensor a, const torch::Tensor& b) { return torch::GradMode::is_enabled() ? a + b : a.add_(b); }
torch::Tensor times(torch::Tensor a, const torch::Tensor& b) { return torch::GradMode::is_enabled() ? a * b : a.mul_(b); }

// Where torch was built without XNNPACK, convolutions stay unpacked.
bool xnnpack_available() {
  static const bool available = at::globalContext().isXNNPACKAvailable() &&
                                c10::Dispatcher::singleton().findSchema({"prepacked::conv2d_clamp_run", ""}).has_value();
  return available;
}

c10::OperatorHandle op(const char* name) { return c10::Dispatcher::singleton().findSchemaOrThrow(name, ""); }

torch::Tensor activate(const torch::Tensor& x, Act act) {
  switch (act) {
    case Act::kRelu: return torch::relu(x);
    case Act::kHardswish: return torch::hardswish(x);
    case Act::kNone: break;
  }
  return x;
}

// torchvision's channel rounding: to a multiple of 8, never below 90 % of v.
int make_divisible(double v, int divisor = 8) {
  int rounded = std::max(divisor, static_cast<int>(v + divisor / 2.0) / divisor * divisor);
  if (rounded < 0.9 * v) rounded += divisor;
  return rounded;
}

constexpr Act RE = Act::kRelu;
constexpr Act HS = Act::kHardswish;

// The MobileNetV3 paper's tables (Large: Table 1, Small: Table 2) with the
// segmentation variant's dilated last stage.
const std::vector<BlockSpec>& large_blocks() {
  static const std::vector<BlockSpec> blocks = {
      {16, 3, 16, 16, false, RE, 1, 1},    {16, 3, 64, 24, false, RE, 2, 1},
      {24, 3, 72, 24, false, RE, 1, 1},    {24, 5, 72, 40, true, RE, 2, 1},
      {40, 5, 120, 40, true, RE, 1, 1},    {40, 5, 120, 40, true, RE, 1, 1},
      {40, 3, 240, 80, false, HS, 2, 1},   {80, 3, 200, 80, false, HS, 1, 1},
      {80, 3, 184, 80, false, HS, 1, 1},   {80, 3, 184, 80, false, HS, 1, 1},
      {80, 3, 480, 112, true, HS, 1, 1},   {112, 3, 672, 112, true, HS, 1, 1},
      {112, 5, 672, 160, true, HS, 2, 2},  {160, 5, 960, 160, true, HS, 1, 2},
      {160, 5, 960, 160, true, HS, 1, 2},
  };
  return blocks;
}

const std::vector<BlockSpec>& small_blocks() {
  static const std::vector<BlockSpec> blocks = {
      {16, 3, 16, 16, true, RE, 2, 1},   {16, 3, 72, 24, false, RE, 2, 1},
      {24, 3, 88, 24, false, RE, 1, 1},  {24, 5, 96, 40, true, HS, 2, 1},
      {40, 5, 240, 40, true, HS, 1, 1},  {40, 5, 240, 40, true, HS, 1, 1},
      {40, 5, 120, 48, true, HS, 1, 1},  {48, 5, 144, 48, true, HS, 1, 1},
      {48, 5, 288, 96, true, HS, 2, 2},  {96, 5, 576, 96, true, HS, 1, 2},
      {96, 5, 576, 96, true, HS, 1, 2},
  };
  return blocks;
}

torch::nn::Conv2d conv1x1(int in, int out, bool bias) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1).bias(bias));
}

}  // namespace

PackedConv::PackedConv(const torch::Tensor& weight, const torch::Tensor& bias, int stride, int padding, int dilation,
                       int groups, bool relu) {
  if (!xnnpack_available()) return;
  const auto pair = [](int v) { return std::vector<int64_t>{v, v}; };
  torch::jit::Stack stack{weight.contiguous(),
                          bias.defined() ? c10::IValue(bias) : c10::IValue(),
                          pair(stride),
                          pair(padding),
                          pair(dilation),
                          static_cast<int64_t>(groups),
                          relu ? c10::IValue(at::Scalar(0.0)) : c10::IValue(),
                          c10::IValue()};
  static const c10::OperatorHandle prepack = op("prepacked::conv2d_clamp_prepack");
  prepack.callBoxed(stack);
  packed_ = std::make_shared<Packed>();
  packed_->context = std::move(stack.front());
}

torch::Tensor PackedConv::run(const torch::Tensor& x) const {
  static const c10::OperatorHandle conv = op("prepacked::conv2d_clamp_run");
  torch::jit::Stack stack{x, packed_->context};
  std::lock_guard<std::mutex> lock(packed_->mutex);
  conv.callBoxed(stack);
  return stack.front().toTensor();
}

PackedConv pack_1x1(const torch::nn::Conv2d& conv, bool relu) {
  return PackedConv(conv->weight.detach(), conv->options.bias() ? conv->bias.detach() : torch::Tensor(), 1, 0, 1, 1, relu);
}

namespace {

torch::Tensor run_1x1(torch::nn::Conv2d plain, const PackedConv& packed, const torch::Tensor& x) {
  return packed ? packed.run(x) : plain(x);
}

}  // namespace

ConvBnImpl::ConvBnImpl(int in, int out, int kernel, int stride, int dilation, int groups, Act act)
    : act_(act), stride_(stride), padding_((kernel - 1) / 2 * dilation), dilation_(dilation), groups_(groups) {
  conv_ = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel)
                                                        .stride(stride)
                                                        .padding(padding_)
                                                        .dilation(dilation)
                                                        .groups(groups)
                                                        .bias(false)));
  // Momentum 0.1, not torchvision's 0.01: with 0.01 the running statistics
  // stay near their initial values for hundreds of steps and eval-mode
  // output is garbage early in training.
  bn_ = register_module("bn", torch::nn::BatchNorm2d(torch::nn::BatchNorm2dOptions(out).eps(1e-3).momentum(0.1)));
  torch::nn::init::kaiming_normal_(conv_->weight, 0.0, torch::kFanOut);
}

torch::Tensor ConvBnImpl::forward(const torch::Tensor& x) {
  if (packed_) {
    torch::Tensor y = packed_.run(x);
    if (act_ == Act::kHardswish) torch::hardswish_(y);  // a ReLU is fused as a clamp
    return y;
  }
  if (fused_) {
    return activate(torch::conv2d(x, fused_weight_, fused_bias_, stride_, padding_, dilation_, groups_), act_);
  }
  return activate(bn_(conv_(x)), act_);
}

void ConvBnImpl::fuse() {
  torch::NoGradGuard no_grad;
  // y = gamma (conv(x) - mean) / sqrt(var + eps) + beta, folded per output channel.
  const torch::Tensor scale = bn_->weight / torch::sqrt(bn_->running_var + bn_->options.eps());
  fused_weight_ = (conv_->weight * scale.view({-1, 1, 1, 1})).contiguous();
  fused_bias_ = (bn_->bias - bn_->running_mean * scale).contiguous();
  fused_ = true;
  // Dilated (depthwise) ones stay with torch::conv2d, which runs them with
  // oneDNN: XNNPACK's dilated kernels measured slower.
  if (dilation_ == 1) packed_ = PackedConv(fused_weight_, fused_bias_, stride_, padding_, dilation_, groups_, act_ == Act::kRelu);
}

void ConvBnImpl::unfuse() {
  fused_ = false;
  fused_weight_ = fused_bias_ = torch::Tensor();
  packed_ = PackedConv();
}

SqueezeExciteImpl::SqueezeExciteImpl(int channels, int squeezed) {
  fc1_ = register_module("fc1", conv1x1(channels, squeezed, true));
  fc2_ = register_module("fc2", conv1x1(squeezed, channels, true));
}

torch::Tensor SqueezeExciteImpl::forward(const torch::Tensor& x) {
  torch::Tensor s = torch::adaptive_avg_pool2d(x, {1, 1});
  s = fc1_packed_ ? fc2_packed_.run(fc1_packed_.run(s)) : fc2_(torch::relu(fc1_(s)));
  return times(x, torch::hardsigmoid(s));  // in place in inference: x is the block's own depthwise output
}

void SqueezeExciteImpl::fuse() {
  fc1_packed_ = pack_1x1(fc1_, /*relu=*/true);
  fc2_packed_ = pack_1x1(fc2_);
}

void SqueezeExciteImpl::unfuse() { fc1_packed_ = fc2_packed_ = PackedConv(); }

InvertedResidualImpl::InvertedResidualImpl(const BlockSpec& b) : residual_(b.stride == 1 && b.in == b.out) {
  // A dilated block keeps its resolution: dilation replaces the stride.
  const int stride = b.dilation > 1 ? 1 : b.stride;
  if (b.expanded != b.in) expand_ = register_module("expand", ConvBn(b.in, b.expanded, 1, 1, 1, 1, b.act));
  depthwise_ = register_module("depthwise", ConvBn(b.expanded, b.expanded, b.kernel, stride, b.dilation, b.expanded, b.act));
  if (b.se) se_ = register_module("se", SqueezeExcite(b.expanded, make_divisible(b.expanded / 4)));
  project_ = register_module("project", ConvBn(b.expanded, b.out, 1, 1, 1, 1, Act::kNone));
}

torch::Tensor InvertedResidualImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = expand_ ? expand_(x) : x;
  y = depthwise_(y);
  if (se_) y = se_(y);
  y = project_(y);
  return residual_ ? plus(y, x) : y;
}

LrasppNetImpl::LrasppNetImpl(const std::string& arch, int low_stride) {
  if (arch != "large" && arch != "small") throw InputError("model arch: must be one of large, small, got " + arch);
  if (low_stride != 4 && low_stride != 8) {
    throw InputError("model low_stride: must be one of 4, 8, got " + std::to_string(low_stride));
  }
  const std::vector<BlockSpec>& specs = arch == "large" ? large_blocks() : small_blocks();
  stem_ = register_module("stem", ConvBn(3, 16, 3, 2, 1, 1, Act::kHardswish));
  std::vector<int> stage_ends;  // torchvision's stage indices, counting the stem as 0
  stage_ends.push_back(-1);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    blocks_.push_back(register_module("block" + std::to_string(i), InvertedResidual(specs[i])));
    if (specs[i].stride > 1) stage_ends.push_back(static_cast<int>(i));
  }
  const int high_in = specs.back().out;
  const int high = 6 * high_in;  // the last 1 x 1 convolution's width (960 Large, 576 Small)
  last_ = register_module("last", ConvBn(high_in, high, 1, 1, 1, 1, Act::kHardswish));
  stage_ends.push_back(static_cast<int>(specs.size()));
  // The low-level branch reads the fourth stage end from the top (stride 8),
  // or the fifth (stride 4).
  low_block_ = stage_ends[stage_ends.size() - (low_stride == 8 ? 4 : 5)];
  const int low = specs[low_block_].out;

  constexpr int kInter = 128;
  head_cbr_ = register_module("head_cbr", ConvBn(high, kInter, 1, 1, 1, 1, Act::kRelu));
  head_scale_ = register_module("head_scale", conv1x1(high, kInter, false));
  low_classifier_ = register_module("low_classifier", conv1x1(low, 1, true));
  high_classifier_ = register_module("high_classifier", conv1x1(kInter, 1, true));

  // ImageNet statistics, as MobileNets are usually fed; harmless from scratch.
  const std::array<float, 3> mean = {0.485f, 0.456f, 0.406f}, std = {0.229f, 0.224f, 0.225f};
  mean_ = torch::tensor({mean[0], mean[1], mean[2]}).view({1, 3, 1, 1});
  inv_std_ = 1.0 / torch::tensor({std[0], std[1], std[2]}).view({1, 3, 1, 1});
  // The same for 8-bit values as one multiply-add: (v / 255 - mean) / std.
  for (int c = 0; c < 3; ++c) {
    input_scale_[c] = 1.0f / (255.0f * std[c]);
    input_offset_[c] = -mean[c] / std[c];
  }
}

namespace {

torch::Tensor bilinear(const torch::Tensor& t, at::IntArrayRef size) {
  namespace F = torch::nn::functional;
  return F::interpolate(t, F::InterpolateFuncOptions()
                               .size(std::vector<int64_t>(size.begin(), size.end()))
                               .mode(torch::kBilinear)
                               .align_corners(false));
}

}  // namespace

torch::Tensor LrasppNetImpl::forward(const torch::Tensor& input) {
  const torch::Tensor x = ((input - mean_) * inv_std_).contiguous(torch::MemoryFormat::ChannelsLast);
  return bilinear(low_logits(x), input.sizes().slice(2));
}

torch::Tensor LrasppNetImpl::normalised_input(const cv::Mat& rgb) const {
  // XNNPACK copies any input not from torch's mobile allocator (which pads
  // the end of every buffer for its vector loads).
  const torch::Tensor nhwc = at::detail::empty_generic({1, rgb.rows, rgb.cols, 3}, c10::GetDefaultMobileCPUAllocator(),
                                                       c10::DispatchKeySet(c10::DispatchKey::CPU), torch::kFloat, c10::nullopt);
  float* out = nhwc.data_ptr<float>();
  for (int r = 0; r < rgb.rows; ++r) {
    const std::uint8_t* in = rgb.ptr<std::uint8_t>(r);
    for (int i = 0; i < rgb.cols * 3; i += 3, out += 3) {
      for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(in[i + c]) * input_scale_[c] + input_offset_[c];
    }
  }
  return nhwc.permute({0, 3, 1, 2});  // NHWC memory seen as NCHW: channels-last
}

torch::Tensor LrasppNetImpl::low_logits(const torch::Tensor& input) {
  torch::Tensor x = stem_(input);
  torch::Tensor low;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    x = blocks_[i](x);
    if (static_cast<int>(i) == low_block_) low = x;
  }
  const torch::Tensor high = last_(x);

  const torch::Tensor gate = torch::sigmoid(run_1x1(head_scale_, head_scale_packed_, torch::adaptive_avg_pool2d(high, {1, 1})));
  const torch::Tensor h = times(head_cbr_(high), gate);
  // The 1 x 1 classifier before the upsampling, which is linear too: the
  // same sum, one channel upsampled instead of 128.
  return plus(run_1x1(low_classifier_, low_classifier_packed_, low),
              bilinear(run_1x1(high_classifier_, high_classifier_packed_, h), low.sizes().slice(2)));
}

void LrasppNetImpl::set_fused(bool fused) {
  for (const auto& m : modules(/*include_self=*/false)) {
    if (auto* c = dynamic_cast<ConvBnImpl*>(m.get())) fused ? c->fuse() : c->unfuse();
    if (auto* s = dynamic_cast<SqueezeExciteImpl*>(m.get())) fused ? s->fuse() : s->unfuse();
  }
  head_scale_packed_ = fused ? pack_1x1(head_scale_) : PackedConv();
  low_classifier_packed_ = fused ? pack_1x1(low_classifier_) : PackedConv();
  high_classifier_packed_ = fused ? pack_1x1(high_classifier_) : PackedConv();
}

}  // namespace detail

namespace {

// glibc hands buffers above M_MMAP_THRESHOLD straight to mmap and back to the
// system on free; on these virtual machines the page faults of re-mapping
// every activation cost more than the arithmetic (inference 2.7x slower).
void tune_allocator() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  });
}

constexpr const char* kFormat = "lavender-segmentation-v1";

}  // namespace

// OpenBLAS's, when the system BLAS is OpenBLAS (tools/install_deps.sh sets
// it); weak, so another BLAS leaves it null.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

void set_threads(int n) {
  if (n < 1) throw std::invalid_argument("threads: must be >= 1, got " + std::to_string(n));
  at::set_num_threads(n);
  // OpenBLAS would also start a thread per core inside every matrix product
  // and spin them between calls (sched_yield): at one torch thread a second
  // core busy for nothing, at two a collapse (Large 19 ms instead of 8).
  // Torch's own threads split the work; BLAS runs on the caller's.
  if (openblas_set_num_threads != nullptr) openblas_set_num_threads(1);
}

int threads() { return at::get_num_threads(); }

void SegmentationModel::Impl::prepare_inference() {
  std::lock_guard<std::mutex> lock(mutex);
  if (inference_ready) return;
  net->eval();
  net->set_fused(true);
  inference_ready = true;
}

void SegmentationModel::Impl::prepare_training() {
  std::lock_guard<std::mutex> lock(mutex);
  net->set_fused(false);
  net->train();
  inference_ready = false;
}

torch::Tensor to_input(const std::vector<const cv::Mat*>& rgb) {
  const int h = rgb.front()->rows, w = rgb.front()->cols;
  torch::Tensor batch = torch::empty({static_cast<int64_t>(rgb.size()), h, w, 3}, torch::kUInt8);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    const cv::Mat& m = *rgb[i];
    if (m.type() != CV_8UC3 || m.rows != h || m.cols != w) {
      throw std::invalid_argument("model input: want CV_8UC3 images of one size");
    }
    std::uint8_t* dst = batch[static_cast<int64_t>(i)].data_ptr<std::uint8_t>();
    for (int r = 0; r < h; ++r) std::memcpy(dst + static_cast<std::size_t>(r) * w * 3, m.ptr(r), static_cast<std::size_t>(w) * 3);
  }
  // NHWC memory seen as NCHW is exactly the channels-last layout: the stem
  // convolution is ~40x faster on it than on NCHW (0.08 ms against 3-4 ms).
  return batch.permute({0, 3, 1, 2}).to(torch::kFloat).mul_(1.0f / 255.0f);
}

SegmentationModel::SegmentationModel(const ModelConfig& config, std::uint64_t seed) {
  tune_allocator();
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  torch::manual_seed(seed);  // initial weights are a function of the seed alone
  impl->net = detail::LrasppNet(config.arch, config.low_stride);
  impl->net->train();
  impl_ = std::move(impl);
}

SegmentationModel::SegmentationModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SegmentationModel::~SegmentationModel() = default;
SegmentationModel::SegmentationModel(SegmentationModel&&) noexcept = default;
SegmentationModel& SegmentationModel::operator=(SegmentationModel&&) noexcept = default;

const ModelConfig& SegmentationModel::config() const { return impl_->config; }

std::int64_t SegmentationModel::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

void SegmentationModel::save(const std::filesystem::path& file) const {
  torch::serialize::OutputArchive archive;
  archive.write("format", c10::IValue(std::string(kFormat)));
  archive.write("arch", c10::IValue(impl_->config.arch));
  archive.write("low_stride", c10::IValue(static_cast<int64_t>(impl_->config.low_stride)));
  impl_->net->save(archive);
  save_archive(archive, file);
}

void save_archive(torch::serialize::OutputArchive& archive, const std::filesystem::path& file) {
  if (file.has_parent_path()) io::create_output_folder(file.parent_path(), file.string());
  const std::filesystem::path tmp = file.string() + ".tmp";
  try {
    archive.save_to(tmp.string());
  } catch (const c10::Error& e) {
    throw InputError(file.string() + ": cannot be written (" + e.what_without_backtrace() + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw InputError(file.string() + ": cannot be replaced (" + ec.message() + ")");
}

void load_archive(torch::serialize::InputArchive& archive, const std::filesystem::path& file, const std::string& what) {
  io::check_input_file(file, what);
  // torch does not check the records' CRC-32s: a damaged record can crash it.
  check_archive_integrity(io::read_file(file), file.string());
  try {
    archive.load_from(file.string());
  } catch (const std::exception&) {
    throw InputError(file.string() + ": not a readable " + what + " (corrupt or truncated?)");
  }
}

SegmentationModel SegmentationModel::load(const std::filesystem::path& file) {
  tune_allocator();
  torch::serialize::InputArchive archive;
  load_archive(archive, file, "model file");
  c10::IValue format, arch;
  if (!archive.try_read("format", format) || !format.isString() || format.toStringRef() != kFormat ||
      !archive.try_read("arch", arch) || !arch.isString()) {
    throw InputError(file.string() + ": not a lavender segmentation model (no '" + kFormat + "' header)");
  }
  auto impl = std::make_unique<Impl>();
  impl->config.arch = arch.toStringRef();
  if (impl->config.arch != "large" && impl->config.arch != "small") {
    throw InputError(file.string() + ": arch: must be one of large, small, got " + impl->config.arch);
  }
  // Files from before low_stride was a choice have the paper's 8.
  c10::IValue low_stride;
  impl->config.low_stride = archive.try_read("low_stride", low_stride) && low_stride.isInt()
                                ? static_cast<int>(low_stride.toInt())
                                : 8;
  if (impl->config.low_stride != 4 && impl->config.low_stride != 8) {
    throw InputError(file.string() + ": low_stride: must be one of 4, 8, got " + std::to_string(impl->config.low_stride));
  }
  impl->net = detail::LrasppNet(impl->config.arch, impl->config.low_stride);
  try {
    impl->net->load(archive);
  } catch (const std::exception&) {
    throw InputError(file.string() + ": weights do not match a '" + impl->config.arch + "' model");
  }
  impl->net->train();
  return SegmentationModel(std::move(impl));
}

namespace {

// XNNPACK's thread pool and torch's OpenMP threads, both spinning while they
// wait, starve each other on two cores: Small at two threads took 170 ms
// instead of 3. With XNNPACK on the caller's thread only OpenMP spreads work.
class NoXnnpackPool {
 public:
  NoXnnpackPool() : previous_(caffe2::_NoPThreadPoolGuard::is_enabled()) { caffe2::_NoPThreadPoolGuard::set_enabled(true); }
  ~NoXnnpackPool() { caffe2::_NoPThreadPoolGuard::set_enabled(previous_); }
  NoXnnpackPool(const NoXnnpackPool&) = delete;
  NoXnnpackPool& operator=(const NoXnnpackPool&) = delete;

 private:
  bool previous_;
};

}  // namespace

cv::Mat SegmentationModel::predict_logits(const cv::Mat& rgb) const {
  if (rgb.empty() || rgb.type() != CV_8UC3) throw std::invalid_argument("predict: want a CV_8UC3 RGB image");
  impl_->prepare_inference();
  c10::InferenceMode guard;
  const NoXnnpackPool no_pool;
  const torch::Tensor low = impl_->net->low_logits(impl_->net->normalised_input(rgb)).contiguous();
  // The final upsampling, bilinear with the half-pixel geometry of torch's
  // (align_corners false), by OpenCV: 17 us at 56 -> 224 against torch's
  // 240 for one channel.
  cv::Mat logits;
  cv::resize(cv::Mat(static_cast<int>(low.size(2)), static_cast<int>(low.size(3)), CV_32F, low.data_ptr<float>()), logits,
             rgb.size(), 0, 0, cv::INTER_LINEAR);
  return logits;
}

cv::Mat SegmentationModel::predict_mask(const cv::Mat& rgb) const {
  const cv::Mat logits = predict_logits(rgb);
  cv::Mat mask(logits.size(), CV_8U);
  for (int r = 0; r < logits.rows; ++r) {
    const float* l = logits.ptr<float>(r);
    std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < logits.cols; ++c) m[c] = l[c] > 0.0f ? 1 : 0;
  }
  return mask;
}

}  // namespace lavender::nn
