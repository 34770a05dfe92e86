#pragma once
// SIGINT/SIGTERM turned into a flag plus callbacks (e.g. waking a waitset), run on a
// dedicated sigwait thread rather than in a signal handler. Construct it first in main,
// before any other thread (Cyclone's included) starts, so they inherit the blocked mask.
#include <atomic>
#include <functional>
#include <map>
#include <mutex>

namespace comap::dds {

class ShutdownSignal {
 public:
  // Keeps a callback registered while it lives; its destructor waits for a running
  // callback, so what the callback touches may be destroyed right after it.
  class Subscription {
   public:
    Subscription(ShutdownSignal* signal, std::size_t id) : signal_(signal), id_(id) {}
    Subscription(Subscription&& o) noexcept : signal_(o.signal_), id_(o.id_) {
      o.signal_ = nullptr;
    }
    Subscription(const Subscription&) = delete;
    Subscription& operator=(const Subscription&) = delete;
    Subscription& operator=(Subscription&&) = delete;
    ~Subscription() {
      if (signal_) signal_->forget(id_);
    }

   private:
    ShutdownSignal* signal_;
    std::size_t id_;
  };

  ShutdownSignal();
  bool requested() const { return requested_.load(); }
  // Called once on the watcher thread when a signal arrives (at once if it already did).
  [[nodiscard]] Subscription on_request(std::function<void()> callback);
  // Ask for shutdown from inside the process (same effect as a signal).
  void request();

 private:
  void fire();
  void forget(std::size_t id);
  std::atomic<bool> requested_{false};
  std::mutex mutex_;
  std::size_t next_id_ = 0;
  std::map<std::size_t, std::function<void()>> callbacks_;
};

}  // namespace comap::dds
