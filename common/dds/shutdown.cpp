#include "dds/shutdown.h"

#include <pthread.h>
#include <signal.h>

#include <thread>

namespace comap::dds {

ShutdownSignal::ShutdownSignal() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([this, set] {
    int sig = 0;
    if (sigwait(&set, &sig) == 0) fire();
  }).detach();
}

ShutdownSignal::Subscription ShutdownSignal::on_request(std::function<void()> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t id = next_id_++;
  if (requested_) {
    callback();
  } else {
    callbacks_.emplace(id, std::move(callback));
  }
  return Subscription(this, id);
}

void ShutdownSignal::forget(std::size_t id) {
  std::lock_guard<std::mutex> lock(mutex_);
  callbacks_.erase(id);
}

void ShutdownSignal::request() { fire(); }

void ShutdownSignal::fire() {
  // Under the lock: a subscriber being destroyed waits until its callback has returned.
  std::lock_guard<std::mutex> lock(mutex_);
  if (requested_.exchange(true)) return;
  for (auto& [id, callback] : callbacks_) {
    try {
      callback();
    } catch (...) {
      // A callback that cannot wake its waitset must not take the process down; the
      // requested flag still ends every loop within its wait timeout.
    }
  }
}

}  // namespace comap::dds
