#include "slave_registry.h"

#include <algorithm>

#include "scan/robot_id.h"

namespace comap::master {

const char* to_string(SlaveState state) {
  switch (state) {
    case SlaveState::idle:
      return "idle";
    case SlaveState::driving:
      return "driving";
    case SlaveState::scanning:
      return "scanning";
    case SlaveState::replaying:
      return "replaying";
    case SlaveState::done:
      return "done";
    case SlaveState::fault:
      return "fault";
    case SlaveState::unknown:
      break;
  }
  return "unknown";
}

SlaveRegistry::SlaveRegistry(SlaveRegistryOptions options) : options_(std::move(options)) {}

bool SlaveRegistry::update(const SlaveHeartbeat& heartbeat, Time now) {
  const bool allowed =
      scan::is_well_formed_robot_id(heartbeat.robot_id) &&
      (options_.allowed_robots.empty() || options_.allowed_robots.count(heartbeat.robot_id) > 0);
  auto it = slaves_.find(heartbeat.robot_id);
  if (!allowed || (it == slaves_.end() && slaves_.size() >= options_.max_slaves &&
                   prune(now) == 0 && slaves_.size() >= options_.max_slaves)) {
    ++refused_;
    return false;
  }
  slaves_[heartbeat.robot_id] = Entry{heartbeat, now};
  return true;
}

std::size_t SlaveRegistry::prune(Time now) {
  std::size_t dropped = 0;
  for (auto it = slaves_.begin(); it != slaves_.end();) {
    if (now - it->second.received > options_.expiry) {
      it = slaves_.erase(it);
      ++dropped;
    } else {
      ++it;
    }
  }
  return dropped;
}

}  // namespace comap::master
