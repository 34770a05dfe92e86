#pragma once
// The slave's bookkeeping of the scans in its outbox (docs/architecture.md: a scan stays on the
// slave until acknowledged). Their bytes wait in the durable outbox (outbox_store.h), written
// before the first send; this tracks which sequence numbers are owed an acknowledgement,
// which are due to be sent, and what the master answered.
//
// A scan is due when it was queued and never sent (just taken from the source, restored from
// the outbox after a restart, or its send timed out), or when it has waited its resend
// interval for an acknowledgement. Why a resend timer: acknowledgements are volatile. An ack
// the master writes before it has matched this slave's ack reader, or one lost to a full
// reader, never arrives; the scan would stay pending for ever and hold a place in the window.
// The master answers "duplicate" for a scan it already stored. The interval doubles at each
// resend of the same scan (up to max_interval), so a master that is only slow is not flooded.
#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scan/ack_status.h"
#include "time/latency_window.h"

namespace comap::slave {

enum class AckEffect {
  completed,  // first acknowledgement of a pending scan: it may be released
  repeated,   // the scan was already acknowledged (the master re-acked a republished scan)
  unknown,    // not pending here (never queued, or queued by an earlier run of the slave)
};

struct ResendOptions {
  std::chrono::steady_clock::duration first_interval = std::chrono::seconds(30);
  std::chrono::steady_clock::duration max_interval = std::chrono::seconds(120);
};

class ScanOutbox {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ScanOutbox(ResendOptions resend = {}) : resend_(resend) {}

  // `seq` is in the durable outbox and not sent yet: due at once. `restored`: it was put there
  // by an earlier run of the slave. A seq already pending or acknowledged is left as it is.
  void queued(std::uint32_t seq, bool restored = false);
  // `seq` was sent at `now`: the first send counts as published, later ones as resends (the
  // interval then doubles, up to max_interval).
  void sent(std::uint32_t seq, Clock::time_point now);
  // The master's answer for `seq`, received at `now`.
  AckEffect acknowledge(std::uint32_t seq, scan::AckStatus status,
                        Clock::time_point now = Clock::now());
  // Pending scans never sent, or sent at least their interval before `now`; in the order they
  // were queued (what an earlier run left first).
  std::vector<std::uint32_t> due(Clock::time_point now) const;
  bool holds(std::uint32_t seq) const { return pending_.count(seq) > 0; }
  // Pending, or acknowledged in this run.
  bool knows(std::uint32_t seq) const { return holds(seq) || done_.count(seq) > 0; }

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t restored() const { return restored_; }
  std::uint64_t published_count() const { return published_; }
  std::uint64_t stored() const { return stored_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t acknowledged() const { return stored_ + duplicates_ + rejected_; }
  std::uint64_t repeated_acks() const { return repeated_; }
  std::uint64_t resends() const { return resends_; }
  // First send to acknowledgement, of the scans sent and acknowledged in this run (resends
  // included: what the robot waited).
  const LatencyWindow& ack_latency() const { return ack_latency_; }

 private:
  struct Pending {
    std::uint64_t order = 0;  // queue position
    bool ever_sent = false;
    Clock::time_point first_sent, last_sent;
    Clock::duration interval;
  };
  ResendOptions resend_;
  std::map<std::uint32_t, Pending> pending_;
  std::set<std::uint32_t> done_;
  LatencyWindow ack_latency_;
  std::uint64_t next_order_ = 0;
  std::uint64_t restored_ = 0, published_ = 0, stored_ = 0, duplicates_ = 0, rejected_ = 0,
                repeated_ = 0, resends_ = 0;
};

}  // namespace comap::slave
