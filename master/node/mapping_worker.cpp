#include "mapping_worker.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "text/printable.h"
#include "time/stamp.h"

namespace comap::master {

namespace {

// How much lower than the other threads the mapping thread is scheduled (Linux: per thread).
constexpr int kMappingNiceness = 5;
// A scan the store could not give back is tried again after this long, this many times.
constexpr auto kRetryAfterUnread = std::chrono::milliseconds(500);
constexpr std::uint64_t kMaxReadAttempts = 120;

}  // namespace

MappingWorker::MappingWorker(MasterState& state) : state_(state) {}

MappingWorker::~MappingWorker() { stop(); }

void MappingWorker::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { run(); });
}

void MappingWorker::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MappingWorker::fuse(const std::vector<ScanToFuse>& scans) {
  if (scans.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.insert(queue_.end(), scans.begin(), scans.end());
    state_.counters.mapping_backlog = queue_.size() + (busy_ ? 1 : 0);
  }
  wake_.notify_one();
}

void MappingWorker::run() {
  // A thread's nice value is its own on Linux (setpriority on the thread id); failing to
  // lower it costs only priority, so the result is not checked.
  setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), kMappingNiceness);
  for (;;) {
    ScanToFuse scan;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      scan = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;  // still in the backlog until fused
    }
    try {
      state_.ingest.fuse_stored(
          scan, [this] { return std::unique_lock<std::shared_mutex>(state_.map_mutex); });
      if (scan.published_ns > 0) {
        const double latency = (to_nanoseconds(comap::now()) - scan.published_ns) * 1e-9;
        std::lock_guard<std::mutex> lock(state_.latency_mutex);
        state_.latency.add(latency);
      }
    } catch (const ScanNotRead& e) {
      // The store cannot give it back now (a failed mount, scan_store.h): it goes back to the
      // front and is tried again on a new connection; after kMaxReadAttempts it is left to a
      // restart, so one scan cannot hold up the rest for ever.
      ++state_.counters.mapping_failures;
      if (++read_attempts_ >= kMaxReadAttempts) {
        spdlog::error(
            "mapping: scan {}#{} could not be read from the store in {} attempts; it stays "
            "stored and a restart maps it: {}",
            text::escape_for_display(scan.robot_id), scan.seq, read_attempts_,
            text::escape_for_display(e.what()));
        read_attempts_ = 0;
      } else {
        if (read_attempts_ == 1)
          spdlog::warn("mapping: scan {}#{} cannot be read from the store; tried again: {}",
                       text::escape_for_display(scan.robot_id), scan.seq,
                       text::escape_for_display(e.what()));
        std::unique_lock<std::mutex> lock(mutex_);
        queue_.push_front(std::move(scan));
        busy_ = false;
        wake_.wait_for(lock, kRetryAfterUnread, [this] { return stopping_; });
        if (stopping_) return;
        lock.unlock();
        reopen_connection();
        continue;
      }
    } catch (const std::exception& e) {
      ++state_.counters.mapping_failures;
      spdlog::error("mapping scan {}#{} failed; it stays stored and a restart maps it: {}",
                    text::escape_for_display(scan.robot_id), scan.seq,
                    text::escape_for_display(e.what()));
    }
    read_attempts_ = 0;
    std::lock_guard<std::mutex> lock(mutex_);
    busy_ = false;
    state_.counters.mapping_backlog = queue_.size();
  }
}

void MappingWorker::reopen_connection() {
  try {
    state_.mapping_store.reopen_reader();  // this thread's connection only
  } catch (const StoreError&) {
    // Not openable now: tried again after the next failed read.
  }
}

}  // namespace comap::master
