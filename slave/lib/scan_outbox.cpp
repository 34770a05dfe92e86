#include "scan_outbox.h"

#include <algorithm>

namespace comap::slave {

void ScanOutbox::published(std::uint32_t seq, Clock::time_point now) {
  if (done_.count(seq)) return;
  if (pending_.emplace(seq, Pending{now, resend_.first_interval}).second) ++published_;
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

std::vector<std::uint32_t> ScanOutbox::due_for_resend(Clock::time_point now) const {
  std::vector<std::uint32_t> due;
  for (const auto& [seq, p] : pending_)
    if (now - p.last_sent >= p.interval) due.push_back(seq);
  return due;
}

void ScanOutbox::resent(std::uint32_t seq, Clock::time_point now) {
  const auto it = pending_.find(seq);
  if (it == pending_.end()) return;
  it->second.last_sent = now;
  it->second.interval = std::min(it->second.interval * 2, resend_.max_interval);
  ++resends_;
}

}  // namespace comap::slave
