#pragma once
// What the master knows of its slaves from their heartbeats (comap/status), for stats and,
// later, task allocation. Anyone on the domain can publish a heartbeat, so the table is
// bounded and every id dropped or refused is counted:
// - an id that is not well formed, or (with a fleet) not one of the fleet's robots, is refused;
// - a slave not heard from for `expiry` is dropped (expired) by prune();
// - the fleet's robots are always kept; the other ids (every id when there is no fleet) are at
//   most max_slaves: a new one beyond that evicts the one heard from least recently, so a
//   flood of made-up ids can churn the table but neither grow it nor lock a real slave out
//   for longer than its next heartbeat.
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
  std::set<std::string> allowed_robots;  // the fleet; empty: any well-formed id
  std::size_t max_slaves = 256;          // ids outside the fleet (every id without a fleet)
  std::chrono::steady_clock::duration expiry = std::chrono::seconds(300);

  // Throws std::invalid_argument naming the option: max_slaves >= 1, expiry > 0.
  void validate() const;
};

class SlaveRegistry {
 public:
  using Time = std::chrono::steady_clock::time_point;
  explicit SlaveRegistry(SlaveRegistryOptions options = {});

  // Keeps the heartbeat, received at `now`; false (and nothing kept) for an id that is not
  // well formed or not in the fleet.
  bool update(const SlaveHeartbeat& heartbeat, Time now);
  // Drops the slaves silent for longer than the expiry; returns how many.
  std::size_t prune(Time now);

  struct Entry {
    SlaveHeartbeat last;
    Time received;
  };
  const std::map<std::string, Entry>& slaves() const { return slaves_; }

  struct Counters {
    std::uint64_t refused = 0;  // malformed or not in the fleet
    std::uint64_t expired = 0;  // dropped by prune()
    std::uint64_t evicted = 0;  // dropped to make room for a newer id outside the fleet
  };
  const Counters& counters() const { return counters_; }
  std::uint64_t refused() const { return counters_.refused; }

 private:
  bool in_fleet(const std::string& id) const { return options_.allowed_robots.count(id) > 0; }
  // Makes room for one more id outside the fleet: expired slaves first, else the one heard
  // from least recently.
  void make_room(Time now);

  SlaveRegistryOptions options_;
  std::map<std::string, Entry> slaves_;
  std::size_t outside_fleet_ = 0;  // entries of slaves_ not in allowed_robots
  Counters counters_;
};

}  // namespace comap::master
