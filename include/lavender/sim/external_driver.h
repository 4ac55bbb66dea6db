// controller.mode: external (docs/external.md): the rows are driven by a
// process of the user's, in lockstep over external::Peer's socket. Each
// camera frame the driver sends goes out with the inputs the scenario
// asks for, and the run waits for the reply: the same replies, the same
// bytes, at any -j and in any shard.
//
//   ExternalControllers controllers;             // one per worker
//   auto driver = controllers.driver_for(plan);  // hello sent, ready read
//   OpenRun run = cache.open(plan, std::move(driver));
//   RunResult r = std::move(run).run_to_end(recorders);
//   controllers.finish(r);                       // end sent
//
// A fault (no reply within timeout_s, the child gone, a malformed or
// out-of-order reply, a command that is not finite) throws external::Fault
// from driver_for() or from the run's decide stage: the run ends as an
// error (external::with_output_tail is its error.txt) and the child has
// been killed and reaped.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "lavender/external/params.h"
#include "lavender/external/peer.h"
#include "lavender/sim/driver.h"
#include "lavender/sim/result.h"
#include "lavender/sim/run_plan.h"

namespace lavender::sim {

class ExternalControllers {
 public:
  ExternalControllers();
  ~ExternalControllers();  // closes every process it still holds
  ExternalControllers(const ExternalControllers&) = delete;
  ExternalControllers& operator=(const ExternalControllers&) = delete;

  // The row driver of `plan`: nullptr unless controller.mode is external.
  // Starts its process (keep: run, or keep: worker and none is running for
  // this command yet), sends hello and waits for ready. Throws
  // external::Fault.
  std::unique_ptr<Driver> driver_for(const RunPlan& plan);
  // The run has ended: sends end with its outcome; a per-run process is
  // closed. Without finish() (the run threw) the next driver_for() starts
  // a fresh process.
  void finish(const RunResult& result);
  // The run threw before finish(): its process, mid-run, is killed.
  void abandon();
  // Closes every kept process (a worker that stops).
  void close_all();

  struct Session;

 private:
  std::map<std::string, std::shared_ptr<Session>> kept_;  // keep: worker, by command
  std::shared_ptr<Session> current_;                      // the run's, until finish()
};

}  // namespace lavender::sim
