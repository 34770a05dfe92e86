#pragma once
// SIGINT/SIGTERM turned into a flag plus callbacks (e.g. waking a waitset), run on a
// dedicated sigwait thread rather than in a signal handler. Construct it first in main,
// before any other thread (Cyclone's included) starts, so they inherit the blocked mask.
#include <atomic>
#include <functional>
#include <mutex>
#include <vector>

namespace comap::dds {

class ShutdownSignal {
 public:
  ShutdownSignal();
  bool requested() const { return requested_.load(); }
  // Called once on the watcher thread when a signal arrives (or immediately if it did).
  void on_request(std::function<void()> callback);
  // Ask for shutdown from inside the process (same effect as a signal).
  void request();
  int signal_number() const { return signal_.load(); }

 private:
  void fire();
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::vector<std::function<void()>> callbacks_;
};

}  // namespace comap::dds
