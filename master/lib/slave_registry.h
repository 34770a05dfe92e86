#pragma once
// What the master knows of its slaves from their heartbeats (comap/status), for stats and,
// later, task allocation. Anyone on the domain can publish a heartbeat, so the table is
// bounded: only well-formed robot ids (and, with a fleet, only the fleet's robots) are kept,
// at most max_slaves of them, and a slave not heard from for `expiry` is dropped.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>

namespace comap::master {

enum class SlaveState { idle, driving, scanning, replaying, done, fault, unknown };
const char* to_string(SlaveState state);

struct SlaveHeartbeat {
  std::string robot_id;
  SlaveState state = SlaveState::unknown;
  std::uint32_t scans_sent = 0, scans_pending = 0;
  float battery = 0;
  std::array<double, 3> position{};
  std::int64_t stamp_ns = 0;  // the slave's own stamp
};

struct SlaveRegistryOptions {
  std::set<std::string> allowed_robots;  // empty: any well-formed id
  std::size_t max_slaves = 256;
  std::chrono::steady_clock::duration expiry = std::chrono::seconds(300);
};

class SlaveRegistry {
 public:
  using Time = std::chrono::steady_clock::time_point;
  explicit SlaveRegistry(SlaveRegistryOptions options = {});

  // Keeps the heartbeat, received at `now`; false (and nothing kept) for an id that is not
  // well formed or not in the fleet, or a new slave when the table is full.
  bool update(const SlaveHeartbeat& heartbeat, Time now);
  // Drops the slaves silent for longer than the expiry; returns how many.
  std::size_t prune(Time now);

  struct Entry {
    SlaveHeartbeat last;
    Time received;
  };
  const std::map<std::string, Entry>& slaves() const { return slaves_; }
  std::uint64_t refused() const { return refused_; }

 private:
  SlaveRegistryOptions options_;
  std::map<std::string, Entry> slaves_;
  std::uint64_t refused_ = 0;
};

}  // namespace comap::master
