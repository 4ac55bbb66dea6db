#include "recorders.h"

#include "lavender/bag/recorder.h"
#include "lavender/video/recorder.h"

namespace lavender::app {

sim::Recorders make_recorders(const sim::RunPlan& plan, const std::filesystem::path& run_dir) {
  sim::Recorders r;
  if (plan.params.loop.record_bag) r.push_back(bag::make_bag_recorder(run_dir));
  if (plan.params.loop.record_video) r.push_back(video::make_video_recorder(run_dir));
  return r;
}

}  // namespace lavender::app
