#include "scan_outbox.h"

namespace comap::slave {

void ScanOutbox::published(std::uint32_t seq) {
  if (done_.count(seq)) return;
  if (pending_.insert(seq).second) ++published_;
}

AckEffect ScanOutbox::acknowledge(std::uint32_t seq, scan::AckStatus status) {
  if (done_.count(seq)) {
    ++repeated_;
    return AckEffect::repeated;
  }
  if (!pending_.erase(seq)) return AckEffect::unknown;
  done_.insert(seq);
  switch (status) {
    case scan::AckStatus::stored:
      ++stored_;
      break;
    // The master already held it (stored before a restart, or the ack was lost).
    case scan::AckStatus::duplicate:
      ++duplicates_;
      break;
    case scan::AckStatus::rejected:
      ++rejected_;
      break;
  }
  return AckEffect::completed;
}

}  // namespace comap::slave
