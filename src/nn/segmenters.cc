#include "lavender/nn/segmenters.h"

#include "lavender/config/search_path.h"
#include "lavender/nn/nn_segmenter.h"
#include "lavender/perception/label_segmenters.h"

namespace lavender::nn {

std::unique_ptr<perception::Segmenter> make_segmenter(const perception::PerceptionParams& params) {
  if (params.segmenter == "nn") {
    // Planning has found a run's model already; replay's is found here.
    const std::string model = params.model.empty() ? perception::kShippedModel : params.model;
    return std::make_unique<NnSegmenter>(config::find_cli_path(model, "perception.model", "model file"));
  }
  return perception::make_basic_segmenter(params);
}

}  // namespace lavender::nn
