#pragma once
// The slave's record of scans published but not yet acknowledged (docs/architecture.md: scans stay
// on the slave until acknowledged). The scan data itself waits in the DDS writer's transient-local
// history, which also republishes it to a master that (re)appears; this tracks which sequence
// numbers are still owed an acknowledgement and when each was last sent.
//
// Why a resend timer: acknowledgements are volatile. An ack the master writes before it has
// matched this slave's ack reader (discovery matches the scan writer and the ack reader
// separately, in either order), or one lost to a full reader, never arrives; the scan would stay
// pending for ever and hold a place in the window. A scan pending longer than the resend interval
// is sent again; the master answers "duplicate" when it already stored it. The interval doubles
// at each resend of the same scan (up to max_interval), so a master that is only slow is not
// flooded.
#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scan/ack_status.h"

namespace comap::slave {

enum class AckEffect {
  completed,  // first acknowledgement of a pending scan: it may be released
  repeated,   // the scan was already acknowledged (the master re-acked a republished scan)
  unknown,    // never published by this slave
};

struct ResendOptions {
  std::chrono::steady_clock::duration first_interval = std::chrono::seconds(30);
  std::chrono::steady_clock::duration max_interval = std::chrono::seconds(120);
};

class ScanOutbox {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ScanOutbox(ResendOptions resend = {}) : resend_(resend) {}

  void published(std::uint32_t seq, Clock::time_point now = Clock::now());
  AckEffect acknowledge(std::uint32_t seq, scan::AckStatus status);
  // Pending scans whose last send is at least their resend interval before `now`, oldest seq
  // first.
  std::vector<std::uint32_t> due_for_resend(Clock::time_point now) const;
  // `seq` was sent again at `now`: its interval doubles (up to max_interval).
  void resent(std::uint32_t seq, Clock::time_point now);

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t published_count() const { return published_; }
  std::uint64_t stored() const { return stored_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t repeated_acks() const { return repeated_; }
  std::uint64_t resends() const { return resends_; }

 private:
  struct Pending {
    Clock::time_point last_sent;
    Clock::duration interval;
  };
  ResendOptions resend_;
  std::map<std::uint32_t, Pending> pending_;
  std::set<std::uint32_t> done_;
  std::uint64_t published_ = 0, stored_ = 0, duplicates_ = 0, rejected_ = 0, repeated_ = 0,
                resends_ = 0;
};

}  // namespace comap::slave
