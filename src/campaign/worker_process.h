// A worker process's side of a batch (batch.h): build the segmenters, say
// so, then run the items the parent names, one after another, on one Worker,
// reporting progress and each result over `fd` (channel.h). Exits when the
// parent closes the socket.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "lavender/campaign/batch.h"

namespace lavender::campaign {

[[noreturn]] void worker_main(int fd, const std::vector<BatchItem>& items, const std::vector<const sim::RunPlan*>& prepare,
                              const sim::SegmenterFactory& make_segmenter, std::size_t fields,
                              const sim::RecorderFactory& make_recorders, std::shared_ptr<const sim::LoadedInputs> loaded);

}  // namespace lavender::campaign
