#include "lavender/sim/batch.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <sstream>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/sim/plots.h"
#include "lavender/sim/report.h"

namespace lavender::sim {
namespace fs = std::filesystem;

RunResult run_here(const RunPlan& run, const fs::path& run_dir, const SegmenterFactory& make_segmenter) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto world = load_world(run.params.world, run.params.robot, run.seed);
  render::Renderer renderer(world->field, world->meshes, run.params.render);
  auto segmenter = make_segmenter(run.params.perception);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RunResult r = simulate(*world, run, renderer, *segmenter);
  r.timing.setup_s += setup;
  const auto t1 = std::chrono::steady_clock::now();
  write_run_files(run_dir, r, run.params.loop.trajectory_every_ticks);
  io::write_bgr(run_dir / "trajectory.png", plot_run(world->field, r));
  r.timing.output_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  // result.json last, now with the output time: its presence marks the run finished.
  io::write_file_atomic(run_dir / "result.json", result_json(r).dump(2) + "\n");
  return r;
}

namespace {

RunResult failed_run(const RunPlan& plan, const std::string& reason) {
  RunResult r = named_result(plan);
  r.outcome = Outcome::kError;
  r.reason = reason;
  return r;
}

// The child's side: run, write, report how it went through the exit status.
[[noreturn]] void child_main(const RunPlan& plan, const fs::path& run_dir, const SegmenterFactory& make_segmenter) {
  int status = 0;
  try {
    fs::create_directories(run_dir);
    run_here(plan, run_dir, make_segmenter);
  } catch (const std::exception& e) {
    try {
      io::write_file_atomic(run_dir / "error.txt", std::string(e.what()) + "\n");
    } catch (...) {
    }
    status = 3;
  }
  std::fflush(nullptr);
  ::_exit(status);
}

std::string read_error(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::exists(run_dir / "error.txt", ec)) return "";
  std::string text = io::read_file(run_dir / "error.txt");
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

class Progress {
 public:
  Progress(std::size_t total, bool bar) : total_(total), bar_(bar), t0_(std::chrono::steady_clock::now()) {}
  void finished(const RunResult& r, bool resumed) {
    ++done_;
    sim_done_ += r.sim_seconds;
    if (bar_) {
      draw();
      return;
    }
    std::fprintf(stderr, "[%zu/%zu] %s: %s%s, rmse %.3f m, path %.2f m, %.1f s simulated\n", done_, total_,
                 r.id.c_str(), r.reason.c_str(), resumed ? " (resumed)" : "", r.metrics.rmse_m, r.metrics.path_m,
                 r.sim_seconds);
  }
  void draw() const {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double sim = sim_done_;
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu runs  %.1f s simulated  %.1fx real time ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done_, total_, sim,
                 wall > 0 ? sim / wall : 0.0);
    if (done_ == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::size_t total_, done_ = 0;
  bool bar_;
  double sim_done_ = 0;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

std::vector<RunResult> run_batch(const std::vector<RunPlan>& runs, const fs::path& dir, const BatchOptions& options,
                                 const SegmenterFactory& make_segmenter) {
  std::vector<RunResult> results(runs.size());
  Progress progress(runs.size(), options.progress_bar);

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path result_file = dir / runs[i].id / "result.json";
    if (options.resume && fs::exists(result_file)) {
      try {
        RunResult r = read_result_json(result_file);
        if (r.config_used == runs[i].config_used) {
          results[i] = std::move(r);
          progress.finished(results[i], true);
          continue;
        }
      } catch (const std::exception&) {
        // An unreadable result is redone.
      }
    }
    todo.push_back(i);
  }

  std::map<pid_t, std::size_t> children;  // pid -> run
  std::size_t next = 0;
  const int jobs = std::max(1, options.jobs);
  std::fflush(nullptr);  // nothing buffered may be written twice by the children
  while (next < todo.size() || !children.empty()) {
    while (next < todo.size() && static_cast<int>(children.size()) < jobs) {
      const std::size_t i = todo[next++];
      const fs::path run_dir = dir / runs[i].id;
      std::error_code ec;
      fs::remove(run_dir / "result.json", ec);
      fs::remove(run_dir / "error.txt", ec);
      const pid_t pid = ::fork();
      if (pid < 0) {
        results[i] = failed_run(runs[i], std::string("error: fork failed: ") + std::strerror(errno));
        continue;
      }
      if (pid == 0) child_main(runs[i], run_dir, make_segmenter);
      children[pid] = i;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = children.find(pid);
    if (it == children.end()) continue;
    const std::size_t i = it->second;
    children.erase(it);
    const fs::path run_dir = dir / runs[i].id;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(run_dir / "result.json")) {
      try {
        results[i] = read_result_json(run_dir / "result.json");
      } catch (const std::exception& e) {
        results[i] = failed_run(runs[i], std::string("error: unreadable result: ") + e.what());
      }
    } else if (WIFSIGNALED(status)) {
      results[i] = failed_run(runs[i], "error: crashed (signal " + std::to_string(WTERMSIG(status)) + ", " +
                                           strsignal(WTERMSIG(status)) + ")");
    } else {
      const std::string message = read_error(run_dir);
      results[i] = failed_run(runs[i], "error: " + (message.empty() ? "exit status " + std::to_string(WEXITSTATUS(status)) : message));
    }
    progress.finished(results[i], false);
  }
  return results;
}

}  // namespace lavender::sim
