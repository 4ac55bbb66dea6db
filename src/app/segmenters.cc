#include "segmenters.h"

#include "lavender/common/error.h"
#include "lavender/perception/label_segmenters.h"

namespace lavender::app {

std::unique_ptr<perception::Segmenter> make_segmenter(const perception::PerceptionParams& params) {
  if (params.segmenter == "nn") {
    throw InputError("perception.segmenter: nn is not built into this version yet");
  }
  return perception::make_basic_segmenter(params);
}

}  // namespace lavender::app
