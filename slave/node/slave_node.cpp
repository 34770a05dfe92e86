#include "slave_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>

#include "dds/bounded_string.h"
#include "dds/cdr.h"
#include "dds/endpoints.h"
#include "dds/robot_partition.h"
#include "text/printable.h"

namespace comap::slave {

namespace {

using Steady = std::chrono::steady_clock;

Steady::duration seconds(double s) {
  return std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(s));
}

scan::AckStatus status_of(comap_msg_AckStatus status) {
  switch (status) {
    case comap_msg_ACK_STORED:
      return scan::AckStatus::stored;
    case comap_msg_ACK_DUPLICATE:
      return scan::AckStatus::duplicate;
    case comap_msg_ACK_REJECTED:
      break;
  }
  return scan::AckStatus::rejected;
}

std::string outbox_path_of(const SlaveNodeOptions& o) {
  return o.outbox_path.empty() ? default_outbox_path(o.robot_id) : o.outbox_path;
}

}  // namespace

nlohmann::json SlaveReport::to_json() const {
  return {{"robot", robot_id},
          {"outbox", outbox},
          {"scans", scans},
          {"restored", restored},
          {"published", published},
          {"stored", stored},
          {"already_stored", already_stored},
          {"rejected", rejected},
          {"repeated_acks", repeated_acks},
          {"pending", pending},
          {"publish_timeouts", publish_timeouts},
          {"resends", resends},
          {"retransmitted_bytes", retransmitted_bytes},
          {"ack_latency_s", ack_latencies}};
}

struct SlaveNode::Endpoints {
  // Scans and heartbeats in the robot's own partition (dds/robot_partition.h): on a secure
  // domain the robot's certificate may publish nowhere else.
  Endpoints(const dds::Participant& p, const std::string& robot_id)
      : acks(p, dds::reliable_qos()),
        scans(p, dds::in_partition(dds::scan_qos(), dds::robot_partition(robot_id))),
        status(p, dds::in_partition(dds::status_qos(), dds::robot_partition(robot_id))) {}
  // The ack reader first, so that its discovery usually precedes the scan writer's; the
  // resend timer covers the case where it does not.
  dds::Reader<comap_msg_ScanAck> acks;
  dds::Writer<comap_msg_Scan> scans;
  dds::Writer<comap_msg_SlaveStatus> status;
};

SlaveNode::SlaveNode(const SlaveNodeOptions& options)
    : options_(options),
      store_(outbox_path_of(options), options.robot_id),
      participant_(options.domain),
      endpoints_(std::make_unique<Endpoints>(participant_, options_.robot_id)),
      writer_statistics_(dds_create_statistics(endpoints_->scans.get())),
      waitset_(participant_),
      outbox_(options.resend) {
  waitset_.attach_data(endpoints_->acks.get());
  last_pose_ = dds::to_wire(Eigen::Isometry3d::Identity());
  // What an earlier run left unacknowledged goes first.
  for (const std::uint32_t seq : store_.pending()) outbox_.queued(seq, true);
  if (outbox_.restored() > 0)
    spdlog::info("{}: outbox {}: {} scans pending from an earlier run; sent first",
                 options_.robot_id, store_.path(), outbox_.restored());
}

SlaveNode::~SlaveNode() = default;

void SlaveNode::stop() {
  stopping_ = true;
  waitset_.wake();
}

SlaveReport SlaveNode::run(ScanSource& source) {
  total_ = source.total();
  spdlog::info("{}: {} scans to send (outbox {})", options_.robot_id, total_, store_.path());
  next_take_ = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                   std::chrono::duration<double>(options_.start_delay_s));
  auto next_status = Steady::now();
  while (!stopping_) {
    take_from_source(source);
    send_due();
    if (source_done_ && outbox_.pending() == 0 && options_.exit_when_done) break;
    waitset_.wait(options_.rate_hz > 0 ? 0.05 : 0.2);
    take_acks();
    unregister_acknowledged();
    if (Steady::now() >= next_status) {
      send_status();
      next_status = Steady::now() + seconds(options_.status_period);
    }
  }
  send_status();
  endpoints_->status.flush();  // the final heartbeat ("done") must leave before the process
  const SlaveReport r = report();
  spdlog::info(
      "{}: {} published, {} stored, {} already stored, {} rejected, {} pending, {} resent, {} "
      "restored from the outbox",
      options_.robot_id, r.published, r.stored, r.already_stored, r.rejected, r.pending, r.resends,
      r.restored);
  return r;
}

SlaveReport SlaveNode::report() const {
  SlaveReport r;
  r.robot_id = options_.robot_id;
  r.outbox = store_.path();
  r.scans = total_;
  r.restored = outbox_.restored();
  r.published = outbox_.published_count();
  r.stored = outbox_.stored();
  r.already_stored = outbox_.duplicates();
  r.rejected = outbox_.rejected();
  r.repeated_acks = outbox_.repeated_acks();
  r.pending = outbox_.pending();
  r.publish_timeouts = publish_timeouts_;
  r.resends = outbox_.resends();
  r.ack_latencies = outbox_.ack_latency().samples();
  if (writer_statistics_ && dds_refresh_statistics(writer_statistics_.get()) == DDS_RETCODE_OK)
    if (const auto* kv = dds_lookup_statistic(writer_statistics_.get(), "rexmit_bytes"))
      r.retransmitted_bytes = kv->u.u64;
  return r;
}

// Each scan is in the outbox, durably, before anything is sent.
void SlaveNode::take_from_source(ScanSource& source) {
  const Steady::duration period = seconds(options_.rate_hz > 0 ? 1.0 / options_.rate_hz : 0.0);
  while (!stopping_ && !source_done_ && outbox_.pending() < options_.window &&
         Steady::now() >= next_take_) {
    std::optional<OutgoingScan> scan = source.next();
    if (!scan) {
      source_done_ = true;
      spdlog::info("{}: the source's {} scans are taken; {} pending in the outbox",
                   options_.robot_id, total_, outbox_.pending());
      return;
    }
    comap_msg_Scan& msg = scan->msg();
    dds::copy_bounded(msg.robot_id, options_.robot_id);  // a log may be replayed as any robot
    if (msg.mesh.edge_factor == 0) {
      msg.mesh.edge_factor = options_.triangulation.edge_factor;
      msg.mesh.range_noise = options_.triangulation.range_noise;
      msg.mesh.noise_factor = options_.triangulation.noise_factor;
      msg.mesh.close_half_turn = options_.triangulation.close_half_turn;
    }
    OutboxScan entry{msg.seq, msg.stamp, dds::encode_cdr(&msg, &comap_msg_Scan_desc)};
    if (outbox_.knows(entry.seq)) {
      // A replay started again after a restart gives what the outbox already holds; the
      // pending copy is the one owed. Another scan under the same number cannot be sent: the
      // master keys scans by (robot, seq) and would answer "already stored".
      const auto pending = store_.get(entry.seq);
      if (outbox_.holds(entry.seq) && pending && pending->payload != entry.payload)
        spdlog::error(
            "{}: scan {} from the source differs from scan {} pending in the outbox {}: "
            "sequence numbers reused; the pending one is sent",
            options_.robot_id, entry.seq, entry.seq, store_.path());
      else if (!outbox_.holds(entry.seq))
        spdlog::warn("{}: the source gave scan {} again; it was acknowledged already",
                     options_.robot_id, entry.seq);
      continue;
    }
    store_.put(entry);  // durable from here on
    outbox_.queued(entry.seq);
    last_pose_ = msg.T_world_robot;
    next_take_ = period.count() == 0 ? Steady::now() : next_take_ + period;
  }
}

// Due scans, oldest first, from the outbox. A write that times out (max blocking time: the
// master's reader is full or the master does not acknowledge) leaves it due for the next turn.
void SlaveNode::send_due() {
  for (const std::uint32_t seq : outbox_.due(Steady::now())) {
    if (stopping_) return;
    const auto entry = store_.get(seq);
    if (!entry)
      throw OutboxError("outbox '" + store_.path() + "': scan " + std::to_string(seq) +
                        " is pending but no longer stored (was the file changed?)");
    dds::ScanSample sample;
    try {
      sample = dds::decode_cdr_as<comap_msg_Scan>(entry->payload, &comap_msg_Scan_desc);
    } catch (const dds::CdrError& e) {
      throw OutboxError("outbox '" + store_.path() + "': scan " + std::to_string(seq) + ": " +
                        e.what());
    }
    if (!endpoints_->scans.try_write(*sample)) {
      ++publish_timeouts_;
      spdlog::warn("{}: publishing scan {} timed out; it stays in the outbox and is sent again",
                   options_.robot_id, seq);
      return;  // the master's reader is full: try again on the next turn
    }
    const std::uint64_t resends_before = outbox_.resends();
    outbox_.sent(seq, Steady::now());
    if (outbox_.resends() > resends_before)
      spdlog::info("{}: scan {} unacknowledged; sent again", options_.robot_id, seq);
  }
}

void SlaveNode::take_acks() {
  std::vector<std::uint32_t> answered;
  endpoints_->acks.take_each([&](const comap_msg_ScanAck& ack, const dds_sample_info_t&) {
    if (std::strncmp(ack.robot_id, options_.robot_id.c_str(), sizeof ack.robot_id) != 0) return;
    const scan::AckStatus status = status_of(ack.status);
    if (outbox_.acknowledge(ack.seq, status) != AckEffect::completed) return;
    answered.push_back(ack.seq);
    if (status == scan::AckStatus::rejected)
      spdlog::warn("{}: scan {} rejected by the master: {}", options_.robot_id, ack.seq,
                   text::escape_for_display(ack.reason));
    const auto done = outbox_.acknowledged();
    if (done % 10 == 0 || done == total_)
      spdlog::info("{}: {}/{} scans acknowledged", options_.robot_id, done, total_);
  });
  if (answered.empty()) return;
  store_.remove(answered);  // the master holds them now (or refused them for good)
  to_unregister_.insert(to_unregister_.end(), answered.begin(), answered.end());
}

// Acknowledged: release each from the writer's transient-local history. Unregistering writes
// too and may time out like a publish; what is left is tried again on the next turn.
void SlaveNode::unregister_acknowledged() {
  std::size_t done = 0;
  for (; done < to_unregister_.size(); ++done) {
    comap_msg_Scan key{};
    dds::copy_bounded(key.robot_id, options_.robot_id);
    key.seq = to_unregister_[done];
    const dds_return_t rc = dds_unregister_instance(endpoints_->scans.get(), &key);
    if (rc == DDS_RETCODE_TIMEOUT) break;
    // Any other failure (an instance this process never wrote) leaves nothing to release.
    if (rc != DDS_RETCODE_OK)
      spdlog::debug("{}: unregistering scan {}: {}", options_.robot_id, key.seq,
                    dds_strretcode(rc));
  }
  to_unregister_.erase(to_unregister_.begin(), to_unregister_.begin() + done);
}

void SlaveNode::send_status() {
  comap_msg_SlaveStatus s{};
  dds::copy_bounded(s.robot_id, options_.robot_id);
  s.stamp = to_nanoseconds(comap::now());
  s.T_world_robot = last_pose_;
  s.state =
      source_done_ && outbox_.pending() == 0 ? comap_msg_SLAVE_DONE : comap_msg_SLAVE_REPLAYING;
  s.battery = 1.0f;
  s.scans_sent = static_cast<std::uint32_t>(outbox_.published_count());
  s.scans_pending = static_cast<std::uint32_t>(outbox_.pending());
  endpoints_->status.write(s);  // best-effort: never blocks
}

}  // namespace comap::slave
