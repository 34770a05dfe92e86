#pragma once
// What became of a scan at the master, the one vocabulary of the store, the ingest step, the
// acknowledgement on the wire (comap_msg_AckStatus) and the slave's outbox.
#include <string_view>

namespace comap::scan {

enum class AckStatus {
  stored,     // stored durably by this delivery
  duplicate,  // already stored (a republished scan): the slave counts it as already stored
  rejected,   // invalid: never stored, the reason goes with the acknowledgement
};

constexpr std::string_view ack_status_name(AckStatus status) {
  switch (status) {
    case AckStatus::stored:
      return "stored";
    case AckStatus::duplicate:
      return "duplicate";
    case AckStatus::rejected:
      return "rejected";
  }
  return "unknown";
}

}  // namespace comap::scan
