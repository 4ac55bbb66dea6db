#include "lavender/sim/batch.h"

#include <cerrno>
#include <fcntl.h>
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
#include "lavender/render/renderer.h"
#include "lavender/sim/plots.h"
#include "lavender/sim/report.h"

namespace lavender::sim {
namespace fs = std::filesystem;

RunResult run_here(const RunPlan& run, const fs::path& run_dir, const SegmenterFactory& make_segmenter,
                   const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto world = load_world(run.params.world, run.params.robot, run.seed);
  render::Context context;
  const render::Scene scene(context, world->field, world->meshes, run.params.render);
  render::View view(scene);
  auto segmenter = make_segmenter(run.params.perception);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RunResult r = simulate(*world, run, view, *segmenter, progress);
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
// `progress_fd` gets the simulated seconds so far, as doubles, about once a
// simulated second; a full pipe drops an update rather than wait.
[[noreturn]] void child_main(const RunPlan& plan, const fs::path& run_dir, const SegmenterFactory& make_segmenter,
                             int progress_fd) {
  int status = 0;
  try {
    fs::create_directories(run_dir);
    run_here(plan, run_dir, make_segmenter, [progress_fd](double sim_seconds) {
      [[maybe_unused]] const ssize_t n = ::write(progress_fd, &sim_seconds, sizeof sim_seconds);
    });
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
      draw(0);
      return;
    }
    std::fprintf(stderr, "[%zu/%zu] %s: %s%s, rmse %.3f m, path %.2f m, %.1f s simulated\n", done_, total_,
                 r.id.c_str(), r.reason.c_str(), resumed ? " (resumed)" : "", r.metrics.rmse_m, r.metrics.path_m,
                 r.sim_seconds);
  }
  // The runs in flight have simulated `running_sim_s` so far.
  void running(double running_sim_s) const {
    if (bar_) draw(running_sim_s);
  }

 private:
  void draw(double running_sim_s) const {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double sim = sim_done_ + running_sim_s;
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu runs  %.1f s simulated  %.1fx real time ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done_, total_, sim,
                 wall > 0 ? sim / wall : 0.0);
    if (done_ == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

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

  struct Child {
    std::size_t run = 0;
    int progress_fd = -1;  // read end of the child's progress pipe
    double sim_s = 0;      // simulated so far, as last reported
  };
  std::map<pid_t, Child> children;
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
      int fds[2];
      if (::pipe2(fds, O_CLOEXEC) != 0) {
        results[i] = failed_run(runs[i], std::string("error: pipe failed: ") + std::strerror(errno));
        continue;
      }
      ::fcntl(fds[1], F_SETFL, O_NONBLOCK);
      const pid_t pid = ::fork();
      if (pid < 0) {
        results[i] = failed_run(runs[i], std::string("error: fork failed: ") + std::strerror(errno));
        ::close(fds[0]);
        ::close(fds[1]);
        continue;
      }
      if (pid == 0) {
        ::close(fds[0]);
        child_main(runs[i], run_dir, make_segmenter, fds[1]);
      }
      ::close(fds[1]);
      children[pid] = {i, fds[0]};
    }
    if (children.empty()) continue;
    // Progress until a child's pipe closes: it has exited (or is exiting).
    std::vector<pollfd> polled;
    std::vector<pid_t> pids;
    for (const auto& [pid, child] : children) polled.push_back({child.progress_fd, POLLIN, 0}), pids.push_back(pid);
    if (::poll(polled.data(), polled.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    pid_t ended = -1;
    for (std::size_t k = 0; k < polled.size(); ++k) {
      if (polled[k].revents == 0) continue;
      Child& child = children[pids[k]];
      double update[64];
      const ssize_t n = ::read(child.progress_fd, update, sizeof update);
      if (n >= static_cast<ssize_t>(sizeof(double))) child.sim_s = update[std::size_t(n) / sizeof(double) - 1];
      const bool closed = n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN);
      if (closed && ended < 0) ended = pids[k];
    }
    double running_sim_s = 0;
    for (const auto& [pid, child] : children) running_sim_s += child.sim_s;
    progress.running(running_sim_s);
    if (ended < 0) continue;
    int status = 0;
    while (::waitpid(ended, &status, 0) < 0 && errno == EINTR) {
    }
    const std::size_t i = children[ended].run;
    ::close(children[ended].progress_fd);
    children.erase(ended);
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
