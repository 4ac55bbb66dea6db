// The recorders a run's settings ask for (loop.record_bag, loop.record_video):
// the one place that knows the recorder libraries, as nn/segmenters.h is for
// segmenters, so that the loop links neither ROS nor a video encoder.
#pragma once

#include "lavender/sim/recorder.h"

namespace lavender::app {

sim::Recorders make_recorders(const sim::RunPlan& plan, const std::filesystem::path& run_dir);

}  // namespace lavender::app
