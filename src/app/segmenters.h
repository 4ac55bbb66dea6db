// Makes any segmenter by name, the network included: the one place that
// knows every segmenter library.
#pragma once

#include <memory>

#include "lavender/perception/params.h"
#include "lavender/perception/segmenter.h"

namespace lavender::app {

std::unique_ptr<perception::Segmenter> make_segmenter(const perception::PerceptionParams& params);

}  // namespace lavender::app
