#include "lavender/nn/segmenters.h"

#include "lavender/common/error.h"
#include "lavender/config/search_path.h"
#include "lavender/nn/nn_segmenter.h"
#include "lavender/nn/torchscript_segmenter.h"
#include "lavender/perception/external_segmenter.h"
#include "lavender/perception/label_segmenters.h"

namespace lavender::nn {

std::unique_ptr<perception::Segmenter> make_segmenter(const perception::PerceptionParams& params) {
  if (params.segmenter == "nn") {
    // Planning has found a run's model already; replay's is found here.
    const std::string model = params.model.empty() ? perception::kShippedModel : params.model;
    return std::make_unique<NnSegmenter>(config::find_cli_path(model, "perception.model", "model file"));
  }
  if (params.segmenter == "torchscript") {
    if (!params.torchscript || params.torchscript->model.empty()) {
      throw InputError("perception.torchscript.model: must name a TorchScript model file when perception.segmenter is "
                       "torchscript");
    }
    perception::TorchScriptParams ts = *params.torchscript;
    ts.model = config::find_cli_path(ts.model, "perception.torchscript.model", "TorchScript model file").string();
    return std::make_unique<TorchScriptSegmenter>(ts, cv::Size(ts.input_width(params.width), ts.input_height(params.height)));
  }
  if (params.segmenter == "external") {
    if (!params.external) throw InputError("perception.external.command: must name the program when perception.segmenter is external");
    return std::make_unique<perception::ExternalSegmenter>(*params.external, params.width, params.height);
  }
  return perception::make_basic_segmenter(params);
}

}  // namespace lavender::nn
