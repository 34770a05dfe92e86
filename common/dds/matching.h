#pragma once
// Who is matched with whom, across topics: the participant behind a sample's writer, and
// whether one of our writers already reaches a reader of that participant.
//
// Why: request/reply and scan/ack pairs are volatile. A server that answers a request before
// its reply writer has matched the requester's reply reader (discovery matches each endpoint
// on its own, in any order) writes a reply that reaches nobody.
#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <deque>
#include <optional>

namespace comap::dds {

// The participant of the remote writer `publication` matched by `reader` (a sample's
// dds_sample_info_t::publication_handle), or nullopt when it is no longer known.
std::optional<dds_guid_t> participant_of_writer(dds_entity_t reader,
                                                dds_instance_handle_t publication);
// Whether `writer` is matched with a reader of `participant`.
bool reaches_participant(dds_entity_t writer, const dds_guid_t& participant);

// Samples (an ack, a request to answer) held until their addressee's participant is reached,
// at most `wait` each; at most `capacity` at once (beyond it the caller goes ahead at once).
template <typename T>
class HeldUntilMatched {
 public:
  using Clock = std::chrono::steady_clock;
  HeldUntilMatched(Clock::duration wait, std::size_t capacity) : wait_(wait), capacity_(capacity) {}

  bool full() const { return held_.size() >= capacity_; }
  bool empty() const { return held_.empty(); }
  void hold(const T& sample, const dds_guid_t& participant) {
    held_.push_back({sample, participant, Clock::now() + wait_});
  }
  // release(sample) for each held sample whose participant is now reached (reaches(guid)) or
  // whose wait is over, in the order they were held.
  template <typename Reaches, typename Release>
  void release_matched(Reaches&& reaches, Release&& release) {
    const auto now = Clock::now();
    for (auto it = held_.begin(); it != held_.end();) {
      if (now < it->deadline && !reaches(it->participant)) {
        ++it;
        continue;
      }
      const T sample = it->sample;
      it = held_.erase(it);
      release(sample);
    }
  }

 private:
  struct Held {
    T sample;
    dds_guid_t participant;
    Clock::time_point deadline;
  };
  Clock::duration wait_;
  std::size_t capacity_;
  std::deque<Held> held_;
};

}  // namespace comap::dds
