#include "slave_registry.h"

#include <stdexcept>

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

void SlaveRegistryOptions::validate() const {
  if (max_slaves < 1) throw std::invalid_argument("slave registry: max_slaves must be >= 1");
  if (expiry <= std::chrono::steady_clock::duration::zero())
    throw std::invalid_argument("slave registry: expiry must be > 0");
}

SlaveRegistry::SlaveRegistry(SlaveRegistryOptions options) : options_(std::move(options)) {
  options_.validate();
}

bool SlaveRegistry::update(const SlaveHeartbeat& heartbeat, Time now) {
  const std::string& id = heartbeat.robot_id;
  const bool fleet_member = in_fleet(id);
  if (!scan::is_well_formed_robot_id(id) || (!options_.allowed_robots.empty() && !fleet_member)) {
    ++counters_.refused;
    return false;
  }
  auto it = slaves_.find(id);
  if (it != slaves_.end()) {
    it->second = Entry{heartbeat, now};
    return true;
  }
  if (!fleet_member) {
    if (outside_fleet_ >= options_.max_slaves) make_room(now);
    ++outside_fleet_;
  }
  slaves_.emplace(id, Entry{heartbeat, now});
  return true;
}

void SlaveRegistry::make_room(Time now) {
  if (prune(now) > 0 && outside_fleet_ < options_.max_slaves) return;
  auto oldest = slaves_.end();
  for (auto it = slaves_.begin(); it != slaves_.end(); ++it)
    if (!in_fleet(it->first) &&
        (oldest == slaves_.end() || it->second.received < oldest->second.received))
      oldest = it;
  if (oldest == slaves_.end()) return;  // max_slaves >= 1, so not reached
  slaves_.erase(oldest);
  --outside_fleet_;
  ++counters_.evicted;
}

std::size_t SlaveRegistry::prune(Time now) {
  std::size_t dropped = 0;
  for (auto it = slaves_.begin(); it != slaves_.end();) {
    if (now - it->second.received > options_.expiry) {
      if (!in_fleet(it->first)) --outside_fleet_;
      it = slaves_.erase(it);
      ++dropped;
    } else {
      ++it;
    }
  }
  counters_.expired += dropped;
  return dropped;
}

}  // namespace comap::master
