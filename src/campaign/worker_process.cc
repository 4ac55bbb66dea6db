#include "worker_process.h"

#include <cstdio>
#include <exception>
#include <string>

#include <malloc.h>
#include <unistd.h>

#include "channel.h"
#include "lavender/external/peer.h"
#include "lavender/io/files.h"

namespace lavender::campaign {

using sim::LoadedInputs;
using sim::RecorderFactory;
using sim::RunPlan;
using sim::SegmenterFactory;
using sim::result_json;
namespace {

namespace fs = std::filesystem;

// Without the parent there is nobody to report to: stop at once.
void send_or_exit(int fd, channel::Type type, std::string_view payload = {}) {
  if (!channel::send(fd, type, payload)) {
    std::fflush(nullptr);
    ::_exit(0);
  }
}

// error.txt gets the whole text (an external process's last output lines
// follow the reason); the result's reason is its first line.
void report_failure(int fd, const BatchItem& item, const std::string& why) {
  try {
    fs::create_directories(item.dir);
    io::write_file_atomic(item.dir / "error.txt", why + (why.empty() || why.back() != '\n' ? "\n" : ""));
  } catch (...) {
    // The parent records the reason either way.
  }
  send_or_exit(fd, channel::Type::kFailed, why.substr(0, why.find('\n')));
}

void run_item(Worker& worker, const BatchItem& item, int fd) {
  try {
    const auto progress = [fd](double sim_s) { send_or_exit(fd, channel::Type::kProgress, channel::pack_double(sim_s)); };
    const Worker::Finished done = worker.run(*item.run, item.dir, progress);
    send_or_exit(fd, channel::Type::kFinished, done.files.result_json + '\0' + done.files.trajectory_csv);
  } catch (const external::Fault& f) {
    report_failure(fd, item, external::with_output_tail(f));
  } catch (const std::exception& e) {
    report_failure(fd, item, e.what());
  } catch (...) {
    report_failure(fd, item, "an exception that is not a std::exception");
  }
}

}  // namespace

void worker_main(int fd, const std::vector<BatchItem>& items, const std::vector<const RunPlan*>& prepare,
                 const SegmenterFactory& make_segmenter, std::size_t fields,
                 const RecorderFactory& make_recorders, std::shared_ptr<const LoadedInputs> loaded) {
  // Frames, masks and histograms are allocated and freed every frame; with
  // glibc's defaults the larger ones are mapped and unmapped each time and
  // their pages faulted in again. Keep them on the heap and the heap whole.
  ::mallopt(M_MMAP_THRESHOLD, 256 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 1 << 30);  // the network's settings (nn/model.h)
  // The process ends with _exit, never leaving this scope: tearing down GL
  // and torch state at exit buys nothing.
  Worker worker(make_segmenter, fields, make_recorders, std::move(loaded));
  try {
    worker.prepare(prepare);
  } catch (const std::exception& e) {
    send_or_exit(fd, channel::Type::kPrepareFailed, e.what());
    std::fflush(nullptr);
    ::_exit(0);
  }
  send_or_exit(fd, channel::Type::kReady);
  while (const auto order = channel::receive(fd)) {
    const std::uint64_t i = channel::unpack_u64(order->payload);
    if (order->type != channel::Type::kRun || i >= items.size()) break;
    run_item(worker, items[i], fd);
  }
  worker.close();
  std::fflush(nullptr);
  ::_exit(0);
}

}  // namespace lavender::campaign
