#pragma once
// Moves the scan store's write-ahead log into the file off the storing thread (scan_store.h,
// set_auto_checkpoint): every 250 ms a passive checkpoint on a connection of its own. Left to
// SQLite, the checkpoint runs inside the commit that fills the log, and that batch's
// acknowledgements wait for a 4 MB copy and a sync. A passive checkpoint never blocks the
// writer; one that fails (a full or failed disk) is tried again on a new connection, and
// meanwhile the log only grows.
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "scan_store.h"

namespace comap::master {

class StoreCheckpointer {
 public:
  explicit StoreCheckpointer(std::string store_path);
  ~StoreCheckpointer();
  StoreCheckpointer(const StoreCheckpointer&) = delete;
  StoreCheckpointer& operator=(const StoreCheckpointer&) = delete;

  void start();
  void stop();

 private:
  void run();

  std::string path_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace comap::master
