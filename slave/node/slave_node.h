#pragma once
// The slave as a DDS node: publishes the scans of its source on comap/scan, keeps each until
// the master acknowledges it on comap/scan_ack (then unregisters it, which frees it from the
// writer's transient-local history), and sends a heartbeat on comap/status. A master that
// (re)appears receives every scan still unacknowledged from that history.
//
// Flow: at most `window` scans wait for acknowledgements; `rate_hz` paces the publishing. A
// publish that times out (the master's reader is full) keeps the scan and tries again. A scan
// that waits longer than its resend interval for its acknowledgement (scan_outbox.h: a lost
// ack) is sent again; the node keeps the scans in flight (at most `window`) for that.
#include <atomic>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "dds/participant.h"
#include "dds/waitset.h"
#include "range/row_triangulation.h"
#include "scan_outbox.h"
#include "scan_source.h"

namespace comap::slave {

struct SlaveNodeOptions {
  dds::DomainOptions domain;
  std::string robot_id;
  std::size_t window = 32;  // scans in flight before waiting for acknowledgements
  double rate_hz = 0;       // 0: as fast as acknowledgements allow
  bool exit_when_done = false;
  double status_period = 1.0;
  ResendOptions resend;
  // How this slave meshes its scans, sent with each scan that carries no recipe of its own,
  // so the master rebuilds exactly that mesh.
  range::TriangulationOptions triangulation;
};

// What the slave saw of its scans' fate, written by --report.
struct SlaveReport {
  std::string robot_id;
  std::size_t scans = 0;  // the source's total
  std::uint64_t published = 0, stored = 0, already_stored = 0, rejected = 0, repeated_acks = 0;
  std::size_t pending = 0;
  std::uint64_t publish_timeouts = 0, resends = 0;
  nlohmann::json to_json() const;
};

class SlaveNode {
 public:
  explicit SlaveNode(const SlaveNodeOptions& options);
  ~SlaveNode();
  SlaveNode(const SlaveNode&) = delete;
  SlaveNode& operator=(const SlaveNode&) = delete;

  // Publishes `source` until stop() (or, with exit_when_done, until every scan is
  // acknowledged); sends a final heartbeat.
  SlaveReport run(ScanSource& source);
  // From any thread (a signal watcher).
  void stop();

 private:
  struct Endpoints;
  void publish_due(ScanSource& source);
  void take_acks();
  void resend_due();
  void send_status();

  SlaveNodeOptions options_;
  dds::Participant participant_;
  std::unique_ptr<Endpoints> endpoints_;
  dds::WaitSet waitset_;
  std::atomic<bool> stopping_{false};
  ScanOutbox outbox_;
  std::optional<OutgoingScan> held_;                 // taken from the source, not yet published
  std::map<std::uint32_t, OutgoingScan> in_flight_;  // published, not yet acknowledged
  bool source_done_ = false;
  std::size_t total_ = 0;
  std::uint64_t publish_timeouts_ = 0;
  comap_msg_Pose last_pose_{};
};

}  // namespace comap::slave
