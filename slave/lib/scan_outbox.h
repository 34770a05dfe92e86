#pragma once
// The slave's record of scans published but not yet acknowledged (docs/architecture.md: scans stay
// on the slave until acknowledged). The scan data itself waits in the DDS writer's transient-local
// history, which also republishes it to a master that (re)appears; this tracks which sequence
// numbers are still owed an acknowledgement.
#include <cstdint>
#include <set>
#include <string>

#include "scan/ack_status.h"

namespace comap::slave {

enum class AckEffect {
  completed,  // first acknowledgement of a pending scan: it may be released
  repeated,   // the scan was already acknowledged (the master re-acked a republished scan)
  unknown,    // never published by this slave
};

class ScanOutbox {
 public:
  void published(std::uint32_t seq);
  AckEffect acknowledge(std::uint32_t seq, scan::AckStatus status);

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t published_count() const { return published_; }
  std::uint64_t stored() const { return stored_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t repeated_acks() const { return repeated_; }

 private:
  std::set<std::uint32_t> pending_;
  std::set<std::uint32_t> done_;
  std::uint64_t published_ = 0, stored_ = 0, duplicates_ = 0, rejected_ = 0, repeated_ = 0;
};

}  // namespace comap::slave
