#pragma once
// The slave as a DDS node: writes each scan of its source to the durable outbox
// (outbox_store.h) and then publishes it on comap/scan; when the master acknowledges it on
// comap/scan_ack (stored, already stored, or rejected) deletes it from the outbox and
// unregisters it, which frees it from the writer's transient-local history; sends a heartbeat
// on comap/status. A master that (re)appears receives every scan still unacknowledged from
// that history; a slave restarted with the same outbox sends what it left pending first.
//
// Flow: at most `window` scans are pending (in the outbox, unacknowledged); `rate_hz` paces
// taking scans from the source. A publish that times out (the master's reader is full, or
// the master stopped acknowledging) leaves the scan due and is tried again on the next turn:
// a write never ends the slave. A scan that waits longer than its resend interval for its
// acknowledgement (scan_outbox.h: a lost ack) is sent again from the outbox.
#include <dds/ddsc/dds_statistics.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dds/participant.h"
#include "dds/waitset.h"
#include "outbox_store.h"
#include "range/row_triangulation.h"
#include "scan_outbox.h"
#include "scan_source.h"

namespace comap::slave {

// Where a robot's outbox is when no path is given: the working directory, one file per robot.
inline std::string default_outbox_path(const std::string& robot_id) {
  return "comap-outbox-" + robot_id + ".db";
}

struct SlaveNodeOptions {
  dds::DomainOptions domain;
  std::string robot_id;
  std::string outbox_path;   // empty: default_outbox_path(robot_id)
  std::size_t window = 32;   // scans pending (unacknowledged) before the source waits
  double rate_hz = 0;        // 0: as fast as acknowledgements allow
  double start_delay_s = 0;  // joined and sending heartbeats, the first scan is taken after this
  bool exit_when_done = false;
  double status_period = 1.0;
  ResendOptions resend;
  // How this slave meshes its scans, sent with each scan that carries no recipe of its own,
  // so the master rebuilds exactly that mesh.
  range::TriangulationOptions triangulation;
};

// What the slave saw of its scans' fate in this run, written by --report.
struct SlaveReport {
  std::string robot_id, outbox;
  std::size_t scans = 0;       // the source's total
  std::uint64_t restored = 0;  // pending in the outbox from an earlier run, sent first
  std::uint64_t published = 0, stored = 0, already_stored = 0, rejected = 0, repeated_acks = 0;
  std::size_t pending = 0;
  std::uint64_t publish_timeouts = 0, resends = 0;
  std::uint64_t retransmitted_bytes = 0;  // DDS-level repairs of lost packets (scan writer)
  std::vector<double> ack_latencies;      // seconds, first send to ack, of this run's scans
  nlohmann::json to_json() const;
};

class SlaveNode {
 public:
  // Opens the outbox (throws OutboxError naming it) and joins the domain.
  explicit SlaveNode(const SlaveNodeOptions& options);
  ~SlaveNode();
  SlaveNode(const SlaveNode&) = delete;
  SlaveNode& operator=(const SlaveNode&) = delete;

  // Sends what the outbox holds, then the scans of `source`, until stop() (or, with
  // exit_when_done, until every scan is acknowledged); sends a final heartbeat.
  SlaveReport run(ScanSource& source);
  // From any thread (a signal watcher).
  void stop();

 private:
  struct Endpoints;
  struct StatisticsDeleter {
    void operator()(dds_statistics* s) const { dds_delete_statistics(s); }
  };
  void take_from_source(ScanSource& source);
  void send_due();
  void take_acks();
  void unregister_acknowledged();
  void send_status();
  SlaveReport report() const;

  SlaveNodeOptions options_;
  OutboxStore store_;
  dds::Participant participant_;
  std::unique_ptr<Endpoints> endpoints_;
  std::unique_ptr<dds_statistics, StatisticsDeleter> writer_statistics_;
  dds::WaitSet waitset_;
  std::atomic<bool> stopping_{false};
  ScanOutbox outbox_;
  std::vector<std::uint32_t> to_unregister_;  // acknowledged; unregistering timed out so far
  bool source_done_ = false;
  std::size_t total_ = 0;
  std::chrono::steady_clock::time_point next_take_{};  // pacing of rate_hz
  std::uint64_t publish_timeouts_ = 0;
  comap_msg_Pose last_pose_{};
};

}  // namespace comap::slave
