#include "ingest_loop.h"

#include <malloc.h>
#include <spdlog/spdlog.h>

#include <thread>

#include "dds/bounded_string.h"
#include "dds/cdr.h"
#include "dds/matching.h"
#include "dds/scan_convert.h"
#include "text/printable.h"

namespace comap::master {

namespace {

using Steady = std::chrono::steady_clock;

// A flood of bad scans must not flood the log: this many rejections are logged one by one per
// report period, the rest only counted in the report line.
constexpr std::uint64_t kRejectionsLoggedPerPeriod = 20;
constexpr auto kReportPeriod = std::chrono::seconds(5);
constexpr auto kFirstStoreRetry = std::chrono::milliseconds(200);
constexpr auto kMaxStoreRetry = std::chrono::seconds(2);
// While a held batch waits for its retry, a turn sleeps at most this long (the waitset would
// wake it at once: the reader still holds the scans not taken).
constexpr auto kHeldTurnSleep = std::chrono::milliseconds(100);

double seconds_since(Steady::time_point t) {
  return std::chrono::duration<double>(Steady::now() - t).count();
}

SlaveState state_of(comap_msg_SlaveState s) {
  switch (s) {
    case comap_msg_SLAVE_IDLE:
      return SlaveState::idle;
    case comap_msg_SLAVE_DRIVING:
      return SlaveState::driving;
    case comap_msg_SLAVE_SCANNING:
      return SlaveState::scanning;
    case comap_msg_SLAVE_REPLAYING:
      return SlaveState::replaying;
    case comap_msg_SLAVE_DONE:
      return SlaveState::done;
    case comap_msg_SLAVE_FAULT:
      return SlaveState::fault;
  }
  return SlaveState::unknown;
}

std::int64_t wall_ns() { return to_nanoseconds(comap::now()); }

template <std::size_t N>
std::string_view view_of(const char (&bounded)[N]) {
  return std::string_view(bounded, strnlen(bounded, N));
}

}  // namespace

IngestLoop::IngestLoop(const dds::Participant& participant, MasterState& state,
                       MappingWorker& mapping, std::size_t batch)
    : state_(state),
      mapping_(mapping),
      batch_(batch),
      scans_(participant, dds::in_default_and_robot_partitions(dds::scan_reader_qos())),
      acks_(participant, dds::ack_qos()),
      status_(participant, dds::in_default_and_robot_partitions(dds::status_qos())) {}

std::size_t IngestLoop::turn() {
  not_reached_this_turn_.clear();
  if (!pending_acks_.empty())
    pending_acks_.release_matched([this](const dds_guid_t& p) { return reaches(p); },
                                  [this](const comap_msg_ScanAck& ack) { write_ack(ack); });
  const std::size_t taken = ingest_batch();
  // The poses the mapping thread fused meanwhile (this thread is the store's one writer).
  if (!held_) state_.ingest.flush_poses();
  take_status();
  return taken;
}

std::size_t IngestLoop::ingest_batch() {
  if (held_) {
    const auto now = Steady::now();
    if (now < retry_at_) {
      std::this_thread::sleep_for(std::min<Steady::duration>(retry_at_ - now, kHeldTurnSleep));
      return 0;
    }
    if (held_cause_ != StoreError::Cause::full) reopen_store();
    Batch batch = std::move(*held_);
    held_.reset();
    return store_and_acknowledge(batch) ? batch.scans.size() : 0;
  }
  Batch batch;
  const Stamp received = comap::now();
  scans_.take_each(
      [&](const comap_msg_Scan& msg, const dds_sample_info_t& info) {
        if (!scan_scopes_.of(info.publication_handle).may_speak_for(view_of(msg.robot_id))) {
          log_not_its_robot("scan", view_of(msg.robot_id));
          return;
        }
        IncomingScan in;
        in.record = dds::from_wire(msg);
        in.payload = dds::encode_cdr(&msg, &comap_msg_Scan_desc);
        in.received = received;
        batch.scans.push_back(std::move(in));
        batch.published_ns.push_back(info.source_timestamp);
        batch.writers.push_back(info.publication_handle);
      },
      batch_);
  if (batch.scans.empty()) return 0;
  state_.counters.scans_taken += batch.scans.size();
  taken_since_trim_ += batch.scans.size();
  return store_and_acknowledge(batch) ? batch.scans.size() : 0;
}

// A full disk passes on the same connection; anything else may have left the connection on a
// mount that failed (scan_store.h), so the held batch is tried on a new one when the store's
// path opens again as the same store. Under the map's write lock: stats reads the store under
// the read lock.
void IngestLoop::reopen_store() {
  try {
    std::unique_lock<std::shared_mutex> lock(state_.map_mutex);
    state_.store.reopen();
    ++state_.store_generation;
    ++reopened_;
  } catch (const StoreError& e) {
    reopen_error_ = text::escape_for_display(e.what());
  }
}

bool IngestLoop::store_and_acknowledge(Batch& batch) {
  ScanIngest::Stored stored;
  try {
    // The map lock only around the store's transaction (stats reads its counters).
    stored = state_.ingest.store(batch.scans, batch.published_ns, [this] {
      return std::unique_lock<std::shared_mutex>(state_.map_mutex);
    });
  } catch (const StoreError& e) {
    // Nothing of the batch was stored, counted, fused or acknowledged; its slaves keep the
    // scans in their outboxes until it is.
    const auto now = Steady::now();
    ++state_.counters.store_failures;
    ++failed_attempts_;
    store_error_ = text::escape_for_display(e.what());
    held_cause_ = e.cause();
    if (!state_.counters.store_refusing) {
      state_.counters.store_refusing = true;
      refusing_since_ = now;
      retry_wait_ = kFirstStoreRetry;
      spdlog::error(
          "scan store {}: {} scans held unacknowledged, stored again every {} s at most "
          "until it accepts them (queries are still answered): {}",
          store_error_cause_name(e.cause()), batch.scans.size(),
          std::chrono::duration<double>(kMaxStoreRetry).count(),
          text::escape_for_display(e.what()));
    } else {
      retry_wait_ = std::min<Steady::duration>(retry_wait_ * 2, kMaxStoreRetry);
    }
    retry_at_ = now + retry_wait_;
    held_ = std::move(batch);
    return false;
  }
  if (state_.counters.store_refusing) {
    spdlog::info(
        "scan store accepts writes again after {:.1f} s and {} refused attempts{}: {} "
        "held scans stored",
        seconds_since(refusing_since_), failed_attempts_,
        reopened_ ? " (on a new connection: the file opened again as the same store)" : "",
        batch.scans.size());
    state_.counters.store_refusing = false;
    failed_attempts_ = 0;
    reopened_ = 0;
    reopen_error_.clear();
  }
  // Fused on the mapping thread; acknowledged now (stored and synced is what an ack means).
  mapping_.fuse(stored.to_fuse);
  const std::vector<IngestOutcome>& outcomes = stored.outcomes;
  for (std::size_t i = 0; i < outcomes.size(); ++i) acknowledge(outcomes[i], batch.writers[i]);
  const std::int64_t acked_ns = wall_ns();
  std::lock_guard<std::mutex> lock(state_.latency_mutex);
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i].status != scan::AckStatus::stored) continue;
    state_.ack_latency.add((acked_ns - batch.published_ns[i]) * 1e-9);
    if (const auto& received = batch.scans[i].received)
      state_.taken_to_ack_latency.add((acked_ns - to_nanoseconds(*received)) * 1e-9);
  }
  return true;
}

bool IngestLoop::reaches(const dds_guid_t& participant) {
  if (reached_.count(participant)) return true;
  if (not_reached_this_turn_.count(participant)) return false;
  if (!dds::reaches_participant(acks_.get(), participant)) {
    not_reached_this_turn_.insert(participant);
    return false;
  }
  if (reached_.size() >= kMaxKnownParticipants) reached_.clear();  // participants come and go
  reached_.insert(participant);
  return true;
}

void IngestLoop::write_ack(const comap_msg_ScanAck& ack) {
  // Keep-last per robot: never waits for a reader that does not acknowledge. A timeout (a
  // full reader in this process) is counted; the slave republishes and is acked again.
  if (!acks_.try_write(ack)) ++state_.counters.acks_timed_out;
}

void IngestLoop::acknowledge(const IngestOutcome& o, dds_instance_handle_t writer) {
  comap_msg_ScanAck ack{};
  dds::copy_bounded(ack.robot_id, o.robot_id);
  ack.seq = o.seq;
  switch (o.status) {
    case scan::AckStatus::stored:
      ack.status = comap_msg_ACK_STORED;
      break;
    case scan::AckStatus::duplicate:
      ack.status = comap_msg_ACK_DUPLICATE;
      break;
    case scan::AckStatus::rejected:
      ack.status = comap_msg_ACK_REJECTED;
      dds::copy_bounded(ack.reason, o.reason + ": " + o.detail);
      ++state_.counters.rejected;
      log_rejection(o);
      break;
  }
  std::optional<dds_guid_t> sender;
  if (const auto it = participant_of_writer_.find(writer); it != participant_of_writer_.end()) {
    sender = it->second;
  } else if ((sender = dds::participant_of_writer(scans_.get(), writer))) {
    if (participant_of_writer_.size() >= kMaxKnownParticipants) participant_of_writer_.clear();
    participant_of_writer_[writer] = *sender;
  }
  if (sender && !pending_acks_.full() && !reaches(*sender)) {
    pending_acks_.hold(ack, *sender);
    return;
  }
  write_ack(ack);
}

void IngestLoop::log_rejection(const IngestOutcome& o) {
  if (rejections_logged_ >= kRejectionsLoggedPerPeriod) {
    ++rejections_unlogged_;
    return;
  }
  ++rejections_logged_;
  // Everything shown comes from the sender: escaped, so it cannot forge a log line.
  spdlog::warn("rejected scan {}#{}: {} ({})", text::escape_for_display(o.robot_id), o.seq,
               o.reason, text::escape_for_display(o.detail));
}

void IngestLoop::log_not_its_robot(const char* what, std::string_view robot_id) {
  ++state_.counters.not_their_robot;
  if (rejections_logged_ >= kRejectionsLoggedPerPeriod) {
    ++rejections_unlogged_;
    return;
  }
  ++rejections_logged_;
  spdlog::warn("dropped a {} of robot '{}' from a writer outside that robot's partition", what,
               text::escape_for_display(std::string(robot_id)));
}

void IngestLoop::take_status() {
  const auto now = Steady::now();
  std::lock_guard<std::mutex> lock(state_.slaves_mutex);
  status_.take_each([&](const comap_msg_SlaveStatus& s, const dds_sample_info_t& info) {
    if (!status_scopes_.of(info.publication_handle).may_speak_for(view_of(s.robot_id))) {
      log_not_its_robot("heartbeat", view_of(s.robot_id));
      return;
    }
    ++state_.counters.heartbeats;
    SlaveHeartbeat h;
    h.robot_id = s.robot_id;
    h.state = state_of(s.state);
    h.scans_sent = s.scans_sent;
    h.scans_pending = s.scans_pending;
    h.battery = s.battery;
    for (int i = 0; i < 3; ++i) h.position[i] = s.T_world_robot.translation[i];
    h.stamp_ns = s.stamp;
    state_.slaves.update(h, now);
  });
}

void IngestLoop::housekeeping() {
  const auto now = Steady::now();
  if (now - last_report_ < kReportPeriod) return;
  last_report_ = now;
  {
    std::lock_guard<std::mutex> lock(state_.slaves_mutex);
    state_.slaves.prune(now);
  }
  std::uint64_t fused = 0;
  std::size_t voxels = 0;
  {
    std::shared_lock<std::shared_mutex> lock(state_.map_mutex);
    fused = state_.ingest.scans_fused();
    voxels = state_.map.size();
  }
  spdlog::info(
      "map: {} scans, {} voxels, {} rejected{}", fused, voxels, state_.counters.rejected.load(),
      rejections_unlogged_ ? fmt::format(" ({} not logged one by one)", rejections_unlogged_)
                           : std::string());
  rejections_logged_ = rejections_unlogged_ = 0;
  if (held_)
    spdlog::warn(
        "scan store still refusing writes after {:.0f} s ({} attempts); {} scans held "
        "unacknowledged, no new scans taken: {}",
        seconds_since(refusing_since_), failed_attempts_, held_->scans.size(), store_error_);
  if (held_ && !reopen_error_.empty())
    spdlog::warn("scan store not opened again on a new connection: {}", reopen_error_);
  // After a burst of large samples the heap keeps its peak (the allocator is tuned to reuse
  // scan buffers, dds/large_samples.h); once the burst is over, hand the free pages back.
  if (taken_since_trim_ > static_cast<std::uint64_t>(dds::kScanReaderSamples)) {
    malloc_trim(0);
    taken_since_trim_ = 0;
  }
}

}  // namespace comap::master
