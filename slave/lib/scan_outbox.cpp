#include "scan_outbox.h"

#include <algorithm>

namespace comap::slave {

void ScanOutbox::queued(std::uint32_t seq, bool restored) {
  if (done_.count(seq)) return;
  if (!pending_.emplace(seq, Pending{next_order_, false, {}, {}, resend_.first_interval}).second)
    return;
  ++next_order_;
  if (restored) ++restored_;
}

void ScanOutbox::sent(std::uint32_t seq, Clock::time_point now) {
  const auto it = pending_.find(seq);
  if (it == pending_.end()) return;  // acknowledged meanwhile
  Pending& p = it->second;
  if (p.ever_sent) {
    p.interval = std::min(p.interval * 2, resend_.max_interval);
    ++resends_;
  } else {
    p.ever_sent = true;
    p.first_sent = now;
    ++published_;
  }
  p.last_sent = now;
}

AckEffect ScanOutbox::acknowledge(std::uint32_t seq, scan::AckStatus status,
                                  Clock::time_point now) {
  if (done_.count(seq)) {
    ++repeated_;
    return AckEffect::repeated;
  }
  const auto it = pending_.find(seq);
  if (it == pending_.end()) return AckEffect::unknown;
  if (it->second.ever_sent)
    ack_latency_.add(std::chrono::duration<double>(now - it->second.first_sent).count());
  pending_.erase(it);
  done_.insert(seq);
  switch (status) {
    case scan::AckStatus::stored:
      ++stored_;
      break;
    // The master already held it (stored before a restart of either side, or the ack was lost).
    case scan::AckStatus::duplicate:
      ++duplicates_;
      break;
    case scan::AckStatus::rejected:
      ++rejected_;
      break;
  }
  return AckEffect::completed;
}

std::vector<std::uint32_t> ScanOutbox::due(Clock::time_point now) const {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> due;
  for (const auto& [seq, p] : pending_)
    if (!p.ever_sent || now - p.last_sent >= p.interval) due.emplace_back(p.order, seq);
  std::sort(due.begin(), due.end());
  std::vector<std::uint32_t> out;
  out.reserve(due.size());
  for (const auto& [order, seq] : due) out.push_back(seq);
  return out;
}

}  // namespace comap::slave
