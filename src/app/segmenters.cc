#include "segmenters.h"

#include "lavender/common/error.h"
#include "lavender/nn/nn_segmenter.h"
#include "lavender/perception/label_segmenters.h"

namespace lavender::app {

std::unique_ptr<perception::Segmenter> make_segmenter(const perception::PerceptionParams& params) {
  if (params.segmenter == "nn") {
    // No shipped weights yet (they need the renderer's dataset): a file must be named.
    if (params.model.empty()) throw InputError("perception.model: nn needs a weights file (none shipped yet)");
    return std::make_unique<nn::NnSegmenter>(params.model);
  }
  return perception::make_basic_segmenter(params);
}

}  // namespace lavender::app
