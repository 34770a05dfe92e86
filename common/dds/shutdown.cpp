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
    if (sigwait(&set, &sig) == 0) {
      signal_ = sig;
      fire();
    }
  }).detach();
}

void ShutdownSignal::on_request(std::function<void()> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (requested_) {
    callback();
    return;
  }
  callbacks_.push_back(std::move(callback));
}

void ShutdownSignal::request() { fire(); }

void ShutdownSignal::fire() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (requested_.exchange(true)) return;
  for (auto& callback : callbacks_) callback();
}

}  // namespace comap::dds
