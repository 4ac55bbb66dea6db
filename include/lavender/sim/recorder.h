// Recorders: things that watch a run between its stages and write files of
// their own into its folder (a ROS bag, a video). The loop knows them only
// through this interface, so the sim library links neither ROS nor a video
// encoder; the program hands the Worker a factory (RecorderFactory) that
// makes the recorders a run's settings ask for.
//
// A recorder reads RunState's const view, never changes the run, except
// that it may ask for more render outputs in begin()
// (RunState::render_all_outputs: a recorder that writes colour when the
// oracle segmenter would skip it): depth and labels are the same bytes
// either way (render/view.h), so the run is unchanged.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "lavender/sim/run.h"

namespace lavender::sim {

class RunRecorder {
 public:
  virtual ~RunRecorder() = default;
  // After start_run, before the first stage. May call run.render_all_outputs().
  virtual void begin(RunState& run) = 0;
  // After each stage; `stage` is the one just run.
  virtual void after(Stage stage, const RunState& run) = 0;
  // The run has ended and its result is made: close the file and give it
  // its final name. A recorder destroyed without end() leaves no final file.
  virtual void end(const RunResult& result) = 0;
};

using Recorders = std::vector<std::unique_ptr<RunRecorder>>;

// The recorders one run asks for (none when it records nothing), writing
// into run_dir (made before their begin()).
using RecorderFactory = std::function<Recorders(const RunPlan& plan, const std::filesystem::path& run_dir)>;

// Drives a started run to its end, every stage followed by the recorders'
// after(), and returns finish()'s result (the recorders' end() has seen
// it): the same run, the same result as without them.
RunResult drive_to_end(RunState&& run, render::View& view, perception::Segmenter& segmenter, Recorders& recorders,
                       const ProgressFn& progress = {});

// simulate() with recorders: start_run, then drive_to_end.
RunResult simulate_recorded(std::shared_ptr<const World> world, const RunPlan& plan, render::View& view,
                            perception::Segmenter& segmenter, Recorders& recorders, const ProgressFn& progress = {},
                            std::unique_ptr<Driver> driver = nullptr);

}  // namespace lavender::sim
