// Makes any segmenter by its perception settings, the network included: the
// one place that knows every segmenter, so that the program, the Python
// module and the tests build them the same way (sim::SegmenterFactory).
#pragma once

#include <memory>

#include "lavender/perception/params.h"
#include "lavender/perception/segmenter.h"

namespace lavender::nn {

// "nn": the network from params.model (the shipped model when empty);
// "torchscript": params.torchscript's model, checked against its contract
// (torchscript_segmenter.h); each found as a command-line path is
// (config/search_path.h); the others: perception::make_basic_segmenter.
// Throws InputError for a model that does not load or fit, or a segmenter
// that does not exist.
std::unique_ptr<perception::Segmenter> make_segmenter(const perception::PerceptionParams& params);

}  // namespace lavender::nn
