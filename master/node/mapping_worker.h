#pragma once
// The master's mapping thread (docs/architecture.md, "One scan's walk"): the ingest loop
// stores a batch, acknowledges it and hands the stored scans here; this thread reads each back
// from the store and registers, optimizes and fuses it (ScanIngest::fuse_stored), in the order
// they were handed over. So an acknowledgement waits for the store's commit only, never for
// mapping: a slow registration or a burst from many robots makes the map lag (the backlog,
// reported in stats), not the acknowledgements, and no scan waits in a slave's outbox for it.
//
// The backlog holds keys, not scans (the scans are in the store), so it costs a few bytes per
// scan however far mapping falls behind. It runs at a lower scheduling priority than the
// ingest and query threads (nice +5 on Linux), so under load the CPU goes to acknowledging and
// answering first. A scan the store cannot give back (an I/O failure, or a connection left on
// a store file the ingest loop has since opened again: ScanNotRead) is tried again every
// 0.5 s on a new connection, up to 60 s; one that cannot be fused for another reason, or not
// read by then, is counted and logged, and left stored: a restarted master maps it
// (ScanIngest::reload).
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "master_state.h"

namespace comap::master {

class MappingWorker {
 public:
  explicit MappingWorker(MasterState& state);
  ~MappingWorker();  // stops: the scan being fused is finished, the rest left stored
  MappingWorker(const MappingWorker&) = delete;
  MappingWorker& operator=(const MappingWorker&) = delete;

  void start();
  void stop();
  // Queues stored scans for fusion (called by the ingest loop after their batch is stored).
  void fuse(const std::vector<ScanToFuse>& scans);

 private:
  void run();
  // A new connection for this thread (the store's path opened again).
  void reopen_connection();

  MasterState& state_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<ScanToFuse> queue_;
  bool busy_ = false;  // a scan taken from the queue is being fused
  bool stopping_ = false;
  std::uint64_t read_attempts_ = 0;  // of the scan at the front; this thread's only
  std::thread thread_;
};

}  // namespace comap::master
