#include "segmenters.h"

#include "lavender/common/error.h"
#include "lavender/nn/nn_segmenter.h"
#include "lavender/perception/label_segmenters.h"
#include "lavender/sim/world.h"

namespace lavender::app {

// The weights `perception.model` names when it is empty: the shipped Small
// model (see assets/models/README.md).
constexpr const char* kDefaultModel = "assets/models/lavender_small.pt";

std::unique_ptr<perception::Segmenter> make_segmenter(const perception::PerceptionParams& params) {
  if (params.segmenter == "nn") {
    return std::make_unique<nn::NnSegmenter>(sim::resolve(params.model.empty() ? kDefaultModel : params.model));
  }
  return perception::make_basic_segmenter(params);
}

}  // namespace lavender::app
