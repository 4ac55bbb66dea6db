// A worker process's side of a batch (batch.h): build the segmenters, say
// so, then run the items the parent names, one after another, on one Worker,
// reporting progress and each result over `fd` (channel.h). Exits when the
// parent closes the socket.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "lavender/sim/batch.h"

namespace lavender::sim {

[[noreturn]] void worker_main(int fd, const std::vector<BatchItem>& items, const std::vector<const RunPlan*>& prepare,
                              const SegmenterFactory& make_segmenter, std::size_t fields,
                              const RecorderFactory& make_recorders, std::shared_ptr<const LoadedInputs> loaded);

}  // namespace lavender::sim
