#include "lavender/campaign/batch.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>

#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/core/utility.hpp>

#include "channel.h"
#include "lavender/common/error.h"
#include "lavender/sim/provenance.h"
#include "lavender/sim/report.h"
#include "worker_process.h"

namespace lavender::campaign {

using sim::Outcome;
using sim::RunPlan;
using sim::RunResult;
using sim::SegmenterFactory;
using sim::changed_inputs;
using sim::named_result;
using sim::parse_result_json;
using sim::parse_trajectory_csv;
using sim::read_result_json;
using sim::software_json;
namespace fs = std::filesystem;

std::vector<BatchItem> batch_items(const std::vector<RunPlan>& runs, const fs::path& dir, const std::string& prefix) {
  std::vector<BatchItem> items;
  items.reserve(runs.size());
  for (const RunPlan& r : runs) items.push_back({&r, dir / r.id, prefix + r.id});
  return items;
}

namespace {

using Clock = std::chrono::steady_clock;

RunResult failed_run(const RunPlan& plan, const std::string& reason) {
  RunResult r = named_result(plan);
  r.outcome = Outcome::kError;
  r.reason = reason;
  return r;
}

// The result a worker sent: result.json's text, a NUL, trajectory.csv's.
RunResult parse_finished(const BatchItem& item, const std::string& payload) {
  const std::size_t nul = payload.find('\0');
  if (nul == std::string::npos) throw std::runtime_error("no trajectory after the result");
  RunResult r = parse_result_json(payload.substr(0, nul), item.dir / "result.json");
  r.trajectory = parse_trajectory_csv(payload.substr(nul + 1), item.dir / "trajectory.csv");
  return r;
}

// The settings of a run itself: its configuration without the keys that
// describe the plan around it (how many runs, the sweep, names). A run is
// the same run when these are the same, whatever else changed in the plan.
nlohmann::json run_settings(nlohmann::json config) {
  if (config.is_object()) {
    for (const char* key : {"name", "description", "runs", "sweep", "corridors"}) config.erase(key);
  }
  return config;
}

// The first key path at which two configurations differ ("controller.v_max").
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path = "") {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      const std::string at = path.empty() ? key : path + "." + key;
      if (!b.contains(key)) return at;
      if (const std::string d = first_difference(value, b.at(key), at); !d.empty()) return d;
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) return path.empty() ? key : path + "." + key;
    }
    return "";
  }
  return a == b ? "" : (path.empty() ? "(the whole configuration)" : path);
}

// Why a finished run is redone under --resume, or "" to keep it.
std::string why_redo(const RunResult& stored, const RunPlan& plan) {
  if (stored.software != software_json()) {
    return "made by " + stored.software.dump() + ", this program is " + software_json().dump();
  }
  if (const std::string key = first_difference(run_settings(stored.config_used), run_settings(plan.config_used));
      !key.empty()) {
    return "its settings changed (" + key + ")";
  }
  return changed_inputs(stored.inputs, plan.inputs);
}

std::string signal_text(int signal) {
  return "signal " + std::to_string(signal) + ", " + strsignal(signal);
}

class Progress {
 public:
  Progress(std::size_t total, bool bar) : total_(total), bar_(bar), t0_(Clock::now()) {}
  void finished(const BatchItem& item, const RunResult& r, bool resumed) {
    ++done_;
    sim_done_ += r.sim_seconds;
    if (bar_) {
      draw(0);
      return;
    }
    char rmse[48] = "no rmse (no part of the row driven)";
    if (r.metrics.rmse_samples > 0) std::snprintf(rmse, sizeof rmse, "rmse %.3f m", r.metrics.rmse_m);
    std::fprintf(stderr, "[%zu/%zu] %s: %s%s, %s, path %.2f m, %.1f s simulated", done_, total_, item.label.c_str(),
                 r.reason.c_str(), resumed ? " (resumed)" : "", rmse, r.metrics.path_m, r.sim_seconds);
    if (!resumed && r.outcome != Outcome::kError) std::fprintf(stderr, ", set-up %.0f ms", 1000 * r.timing.setup_s);
    std::fprintf(stderr, "\n");
  }
  // The runs in flight have simulated `running_sim_s` so far.
  void running(double running_sim_s) const {
    if (bar_) draw(running_sim_s);
  }

 private:
  void draw(double running_sim_s) const {
    const double wall = std::chrono::duration<double>(Clock::now() - t0_).count();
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
  Clock::time_point t0_;
};

// One worker process as the parent sees it.
struct WorkerProcess {
  pid_t pid = -1;
  int fd = -1;  // the parent's end of its socket
  channel::Reader reader;
  bool ready = false;                // its segmenters are built
  std::optional<std::size_t> item;   // the item it runs
  double sim_s = 0;                  // that run's simulated seconds, as last reported
  Clock::time_point last_heard;
  bool killed_as_hung = false;
  bool gone = false;                 // its socket has closed
};

}  // namespace

struct Batch::Impl {
  const std::vector<BatchItem>& items;
  BatchOptions options;
  SegmenterFactory make_segmenter;
  std::vector<std::pair<std::size_t, RunResult>> resumed;
  std::vector<std::pair<std::size_t, std::string>> redone;  // finished before, run again: why
  std::vector<std::size_t> todo;        // items to run, in list order
  std::vector<const RunPlan*> plans;    // their runs, for the workers' segmenters
  std::size_t next = 0;                 // the next of `todo` to hand out
  std::size_t finished = 0;             // of `todo`
  std::vector<WorkerProcess> workers;
  std::optional<std::string> cannot_prepare;  // a replacement worker could not build its segmenters

  Impl(const std::vector<BatchItem>& items, BatchOptions options, SegmenterFactory make_segmenter)
      : items(items), options(std::move(options)), make_segmenter(std::move(make_segmenter)) {}

  void find_resumed() {
    for (std::size_t i = 0; i < items.size(); ++i) {
      const fs::path result_file = items[i].dir / "result.json";
      if (options.resume && fs::exists(result_file)) {
        std::string why;
        try {
          RunResult r = read_result_json(result_file);
          why = why_redo(r, *items[i].run);
          if (why.empty()) {
            resumed.emplace_back(i, std::move(r));
            continue;
          }
        } catch (const std::exception& e) {
          why = std::string("its result does not read back (") + e.what() + ")";
        }
        redone.emplace_back(i, why);
      }
      todo.push_back(i);
      plans.push_back(items[i].run);
    }
  }

  // A run that runs again keeps nothing of an earlier attempt (a bag or a
  // video its settings no longer ask for).
  void clear_todo_folders() const {
    for (std::size_t i : todo) {
      std::error_code ec;
      if (!fs::is_directory(items[i].dir, ec)) continue;
      for (const fs::directory_entry& e : fs::directory_iterator(items[i].dir)) fs::remove_all(e.path());
    }
  }

  void spawn() {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
      throw std::runtime_error(std::string("batch: socketpair failed: ") + std::strerror(errno));
    }
    const pid_t parent = ::getpid();
    std::fflush(nullptr);  // nothing buffered may be written twice
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(std::string("batch: fork failed: ") + std::strerror(errno));
    }
    if (pid == 0) {
      // Only its own socket: a worker holding another's would keep that one
      // from seeing the parent go.
      ::close(fds[0]);
      for (const WorkerProcess& w : workers) ::close(w.fd);
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(0);
      worker_main(fds[1], items, plans, make_segmenter, options.fields_per_worker, options.make_recorders, options.loaded);
    }
    ::close(fds[1]);
    WorkerProcess w;
    w.pid = pid;
    w.fd = fds[0];
    w.last_heard = Clock::now();
    workers.push_back(std::move(w));
  }

  // Waits up to timeout_ms for messages; reads them and marks the workers whose socket closed.
  void poll_workers(int timeout_ms) {
    std::vector<pollfd> polled;
    for (const WorkerProcess& w : workers) polled.push_back({w.fd, POLLIN, 0});
    if (::poll(polled.data(), polled.size(), timeout_ms) < 0) {
      if (errno == EINTR) return;
      throw std::runtime_error(std::string("batch: poll failed: ") + std::strerror(errno));
    }
    for (std::size_t k = 0; k < polled.size(); ++k) {
      if (polled[k].revents != 0 && !workers[k].reader.read_from(workers[k].fd)) workers[k].gone = true;
    }
  }

  // An idle worker ends when its socket closes; one that is busy is killed.
  ~Impl() {
    for (WorkerProcess& w : workers) {
      if (w.item || !w.ready) ::kill(w.pid, SIGKILL);
      reap(w);
    }
  }

  // How a gone worker ended, for the run it had.
  std::string reap(WorkerProcess& w) {
    ::close(w.fd);
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (w.killed_as_hung) {
      return "error: hung: no word from its worker for " + std::to_string(static_cast<int>(options.stall_timeout_s)) +
             " s (killed)";
    }
    if (WIFSIGNALED(status)) return "error: crashed (" + signal_text(WTERMSIG(status)) + ")";
    return "error: its worker exited (status " + std::to_string(WEXITSTATUS(status)) + ") in the middle of the run";
  }
};

Batch::Batch(const std::vector<BatchItem>& items, BatchOptions options, SegmenterFactory make_segmenter)
    : impl_(std::make_unique<Impl>(items, std::move(options), std::move(make_segmenter))) {
  Impl& b = *impl_;
  // Workers are forked at any time, replacements after the parent has drawn
  // reports: a thread pool in the parent (OpenCV's TBB) would reach them
  // half copied. OpenCV runs its loops on the calling thread from here on,
  // in the parent and in every worker (the runs' frames are small).
  cv::setNumThreads(0);
  b.find_resumed();
  const std::size_t n = std::min<std::size_t>(std::max(1, b.options.jobs), b.todo.size());
  for (std::size_t k = 0; k < n; ++k) b.spawn();
  // Every worker builds the segmenters before any run starts.
  while (std::any_of(b.workers.begin(), b.workers.end(), [](const WorkerProcess& w) { return !w.ready; })) {
    b.poll_workers(-1);
    for (WorkerProcess& w : b.workers) {
      while (auto m = w.reader.next()) {
        if (m->type == channel::Type::kReady) w.ready = true;
        if (m->type == channel::Type::kPrepareFailed) throw InputError(m->payload);
      }
      if (w.gone && !w.ready) {
        throw InputError("perception: building the segmenter ended its worker: " + b.reap(w));
      }
    }
  }
}

Batch::~Batch() = default;

std::size_t Batch::to_run() const { return impl_->todo.size(); }

void Batch::run(const ResultFn& on_result) {
  Impl& b = *impl_;
  Progress progress(b.items.size(), b.options.progress_bar);
  for (const auto& [i, why] : b.redone) std::fprintf(stderr, "%s: redone: %s\n", b.items[i].label.c_str(), why.c_str());
  b.clear_todo_folders();
  for (auto& [i, r] : b.resumed) {
    progress.finished(b.items[i], r, true);
    on_result(i, std::move(r), true);
  }
  b.resumed.clear();

  const auto finish = [&](WorkerProcess& w, RunResult&& r) {
    const std::size_t i = *w.item;
    w.item.reset();
    ++b.finished;
    progress.finished(b.items[i], r, false);
    on_result(i, std::move(r), false);
  };

  while (b.finished < b.todo.size()) {
    // Hand out the next items, in list order, to every idle worker.
    for (WorkerProcess& w : b.workers) {
      if (!w.ready || w.item || w.gone || b.next >= b.todo.size()) continue;
      const std::size_t i = b.todo[b.next++];
      std::error_code ec;
      fs::remove(b.items[i].dir / "result.json", ec);
      fs::remove(b.items[i].dir / "error.txt", ec);
      w.item = i;
      w.sim_s = 0;
      w.last_heard = Clock::now();
      if (b.options.on_start) b.options.on_start(i);
      if (!channel::send(w.fd, channel::Type::kRun, channel::pack_u64(i))) w.gone = true;
    }
    // Items nobody can run: a replacement could not build its segmenters.
    if (b.cannot_prepare && b.workers.empty()) {
      while (b.next < b.todo.size()) {
        const std::size_t i = b.todo[b.next++];
        ++b.finished;
        RunResult r = failed_run(*b.items[i].run, "error: " + *b.cannot_prepare);
        progress.finished(b.items[i], r, false);
        on_result(i, std::move(r), false);
      }
      break;
    }

    b.poll_workers(1000);
    const auto now = Clock::now();
    for (WorkerProcess& w : b.workers) {
      while (auto m = w.reader.next()) {
        w.last_heard = now;
        switch (m->type) {
          case channel::Type::kReady:
            w.ready = true;
            break;
          case channel::Type::kPrepareFailed:
            b.cannot_prepare = m->payload;
            break;
          case channel::Type::kProgress:
            w.sim_s = channel::unpack_double(m->payload);
            if (b.options.on_progress && w.item) b.options.on_progress(*w.item, w.pid, w.sim_s);
            break;
          case channel::Type::kFinished:
            if (!w.item) break;
            try {
              finish(w, parse_finished(b.items[*w.item], m->payload));
            } catch (const std::exception& e) {
              finish(w, failed_run(*b.items[*w.item].run, std::string("error: unreadable result: ") + e.what()));
            }
            break;
          case channel::Type::kFailed:
            if (w.item) finish(w, failed_run(*b.items[*w.item].run, "error: " + m->payload));
            break;
          case channel::Type::kRun:
            break;
        }
      }
      const double silent_s = std::chrono::duration<double>(now - w.last_heard).count();
      if (w.item && !w.gone && !w.killed_as_hung && silent_s > b.options.stall_timeout_s) {
        ::kill(w.pid, SIGKILL);
        w.killed_as_hung = true;
      }
    }
    // Gone workers: their run fails with the reason, and a fresh worker
    // takes their place while there is work left.
    std::size_t replacements = 0;
    for (auto it = b.workers.begin(); it != b.workers.end();) {
      if (!it->gone && !(b.cannot_prepare && !it->ready)) {
        ++it;
        continue;
      }
      const std::string why = b.reap(*it);
      if (it->item) finish(*it, failed_run(*b.items[*it->item].run, why));
      it = b.workers.erase(it);
      ++replacements;
    }
    if (!b.cannot_prepare) {
      for (; replacements > 0 && b.next < b.todo.size(); --replacements) b.spawn();
    }
    double running_sim_s = 0;
    for (const WorkerProcess& w : b.workers) running_sim_s += w.item ? w.sim_s : 0.0;
    progress.running(running_sim_s);
  }
}

std::vector<RunResult> run_batch(const std::vector<BatchItem>& items, const BatchOptions& options,
                                 const SegmenterFactory& make_segmenter) {
  std::vector<RunResult> results(items.size());
  Batch batch(items, options, make_segmenter);
  batch.run([&](std::size_t i, RunResult&& r, bool) { results[i] = std::move(r); });
  return results;
}

}  // namespace lavender::campaign
