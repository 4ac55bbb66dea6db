// The torch side of the network (src/nn/net.h): batch-norm folding and the
// inference input layout. This file includes torch and takes ~20 s to build.
#include "../../src/nn/net.h"

#include <gtest/gtest.h>

namespace lavender::nn::detail {
namespace {

TEST(LrasppNet, FoldedBatchNormGivesTheSameOutput) {
  torch::manual_seed(3);
  LrasppNet net("small", 4);
  {
    // Non-trivial batch-norm state: random affine terms, and running
    // statistics moved by a few training-mode passes.
    torch::NoGradGuard no_grad;
    for (const auto& m : net->modules(false)) {
      if (auto* bn = dynamic_cast<torch::nn::BatchNorm2dImpl*>(m.get())) {
        bn->weight.uniform_(0.5, 1.5);
        bn->bias.uniform_(-0.2, 0.2);
      }
    }
    net->train();
    for (int i = 0; i < 5; ++i) net->forward(torch::rand({2, 3, 64, 64}));
  }
  net->eval();
  const torch::Tensor x = torch::rand({1, 3, 96, 128}).contiguous(torch::MemoryFormat::ChannelsLast);
  torch::NoGradGuard no_grad;
  const torch::Tensor plain = net->forward(x);
  net->set_fused(true);
  const torch::Tensor fused = net->forward(x);
  // Folding reorders float arithmetic only: agreement to ~1e-4 of the
  // output's scale after 30-odd layers.
  const double scale = plain.abs().max().item<double>();
  EXPECT_LT((plain - fused).abs().max().item<double>(), 1e-4 * scale + 1e-5);
  net->set_fused(false);
  EXPECT_EQ((plain - net->forward(x)).abs().max().item<double>(), 0.0);
}

TEST(LrasppNet, BatchNormMomentumIsNotTorchvisions) {
  // 0.01 leaves running statistics at their initial values for hundreds of
  // steps; 0.1 tracks them within a few dozen.
  LrasppNet net("large", 4);
  int count = 0;
  for (const auto& m : net->modules(false)) {
    if (auto* bn = dynamic_cast<torch::nn::BatchNorm2dImpl*>(m.get())) {
      EXPECT_DOUBLE_EQ(bn->options.momentum().value(), 0.1);
      ++count;
    }
  }
  EXPECT_GT(count, 40);
}

TEST(ToInput, IsChannelsLastFloatInUnitRange) {
  cv::Mat rgb(4, 5, CV_8UC3, cv::Scalar(255, 0, 51));
  const torch::Tensor t = to_input({&rgb});
  EXPECT_EQ(t.sizes(), (std::vector<int64_t>{1, 3, 4, 5}));
  EXPECT_TRUE(t.is_contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_FLOAT_EQ(t[0][0][2][3].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(t[0][1][2][3].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(t[0][2][2][3].item<float>(), 0.2f);
}

}  // namespace
}  // namespace lavender::nn::detail
