#include "slave_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>

#include "dds/bounded_string.h"
#include "dds/endpoints.h"
#include "dds/robot_partition.h"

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

}  // namespace

nlohmann::json SlaveReport::to_json() const {
  return {{"robot", robot_id},
          {"scans", scans},
          {"published", published},
          {"stored", stored},
          {"already_stored", already_stored},
          {"rejected", rejected},
          {"repeated_acks", repeated_acks},
          {"pending", pending},
          {"publish_timeouts", publish_timeouts},
          {"resends", resends}};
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
      participant_(options.domain),
      endpoints_(std::make_unique<Endpoints>(participant_, options_.robot_id)),
      waitset_(participant_),
      outbox_(options.resend) {
  waitset_.attach_data(endpoints_->acks.get());
  last_pose_ = dds::to_wire(Eigen::Isometry3d::Identity());
}

SlaveNode::~SlaveNode() = default;

void SlaveNode::stop() {
  stopping_ = true;
  waitset_.wake();
}

SlaveReport SlaveNode::run(ScanSource& source) {
  total_ = source.total();
  spdlog::info("{}: {} scans to send", options_.robot_id, total_);
  const Steady::duration period = seconds(options_.rate_hz > 0 ? 1.0 / options_.rate_hz : 0.0);
  auto next_publish = Steady::now();
  auto next_status = Steady::now();
  while (!stopping_) {
    while (!stopping_ && !source_done_ && outbox_.pending() < options_.window &&
           Steady::now() >= next_publish) {
      const std::uint64_t before = outbox_.published_count();
      publish_due(source);
      if (outbox_.published_count() == before) break;  // source done, or the write timed out
      next_publish = period.count() == 0 ? Steady::now() : next_publish + period;
    }
    if (source_done_ && outbox_.pending() == 0 && options_.exit_when_done) break;
    waitset_.wait(period.count() > 0 ? 0.05 : 0.2);
    take_acks();
    resend_due();
    if (Steady::now() >= next_status) {
      send_status();
      next_status = Steady::now() + seconds(options_.status_period);
    }
  }
  send_status();
  endpoints_->status.flush();  // the final heartbeat ("done") must leave before the process
  SlaveReport report{options_.robot_id,         total_,
                     outbox_.published_count(), outbox_.stored(),
                     outbox_.duplicates(),      outbox_.rejected(),
                     outbox_.repeated_acks(),   outbox_.pending(),
                     publish_timeouts_,         outbox_.resends()};
  spdlog::info("{}: {} published, {} stored, {} already stored, {} rejected, {} pending",
               options_.robot_id, report.published, report.stored, report.already_stored,
               report.rejected, report.pending);
  return report;
}

void SlaveNode::publish_due(ScanSource& source) {
  if (!held_) {
    held_ = source.next();
    if (!held_) {
      source_done_ = true;
      return;
    }
    comap_msg_Scan& msg = held_->msg();
    dds::copy_bounded(msg.robot_id, options_.robot_id);  // a log may be replayed as any robot
    if (msg.mesh.edge_factor == 0) {
      msg.mesh.edge_factor = options_.triangulation.edge_factor;
      msg.mesh.range_noise = options_.triangulation.range_noise;
      msg.mesh.noise_factor = options_.triangulation.noise_factor;
      msg.mesh.close_half_turn = options_.triangulation.close_half_turn;
    }
  }
  const comap_msg_Scan& msg = held_->msg();
  if (!endpoints_->scans.try_write(msg)) {
    ++publish_timeouts_;
    spdlog::warn("{}: publishing scan {} timed out; it stays and is sent again", options_.robot_id,
                 msg.seq);
    return;
  }
  const std::uint32_t seq = msg.seq;
  outbox_.published(seq, Steady::now());
  last_pose_ = msg.T_world_robot;
  in_flight_.emplace(seq, std::move(*held_));
  held_.reset();
}

void SlaveNode::resend_due() {
  const auto now = Steady::now();
  for (const std::uint32_t seq : outbox_.due_for_resend(now)) {
    const auto it = in_flight_.find(seq);
    if (it == in_flight_.end()) continue;
    if (!endpoints_->scans.try_write(it->second.msg())) {
      ++publish_timeouts_;
      return;  // the master's reader is full: try again on the next turn
    }
    outbox_.resent(seq, now);
    spdlog::info("{}: scan {} unacknowledged; sent again", options_.robot_id, seq);
  }
}

void SlaveNode::take_acks() {
  endpoints_->acks.take_each([&](const comap_msg_ScanAck& ack, const dds_sample_info_t&) {
    if (std::strncmp(ack.robot_id, options_.robot_id.c_str(), sizeof ack.robot_id) != 0) return;
    const scan::AckStatus status = status_of(ack.status);
    if (outbox_.acknowledge(ack.seq, status) != AckEffect::completed) return;
    in_flight_.erase(ack.seq);
    if (status == scan::AckStatus::rejected)
      spdlog::warn("{}: scan {} rejected by the master: {}", options_.robot_id, ack.seq,
                   ack.reason);
    // Acknowledged: release it from the writer's transient-local history.
    comap_msg_Scan key{};
    dds::copy_bounded(key.robot_id, options_.robot_id);
    key.seq = ack.seq;
    endpoints_->scans.unregister(key);
    const auto done = outbox_.stored() + outbox_.duplicates() + outbox_.rejected();
    if (done % 10 == 0 || done == total_)
      spdlog::info("{}: {}/{} scans acknowledged", options_.robot_id, done, total_);
  });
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
