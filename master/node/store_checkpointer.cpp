#include "store_checkpointer.h"

#include <chrono>

namespace comap::master {

namespace {

constexpr auto kPeriod = std::chrono::milliseconds(250);

}  // namespace

StoreCheckpointer::StoreCheckpointer(std::string store_path) : path_(std::move(store_path)) {}

StoreCheckpointer::~StoreCheckpointer() { stop(); }

void StoreCheckpointer::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { run(); });
}

void StoreCheckpointer::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void StoreCheckpointer::run() {
  std::optional<ScanStore> store;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, kPeriod, [this] { return stopping_; })) {
    lock.unlock();
    try {
      if (!store) store.emplace(path_);
      store->checkpoint();
    } catch (const StoreError&) {
      store.reset();  // a new connection next time (the file may have been mounted again)
    }
    lock.lock();
  }
}

}  // namespace comap::master
