#pragma once
// The master's ingest turn (docs/architecture.md, "One scan's walk"): take a batch of scans
// from comap/scan, validate and store them (ScanIngest::store, one transaction per batch),
// hand the stored ones to the mapping thread (mapping_worker.h), acknowledge each on
// comap/scan_ack, and take the slaves' heartbeats from comap/status.
// Runs on the node's main thread; queries are answered on another (query_service.h), so a
// flood of scans never starves them. An ack whose slave's ack reader this writer does not
// reach yet (discovery is still matching it, dds/matching.h) waits up to 5 s for it.
//
// A scan is acknowledged only after its batch is committed (and synced) in the store. A batch
// the store refuses (a full disk, a read-only file: StoreError) is held unacknowledged and
// stored again every 0.2 s, doubling to 2 s, until it succeeds (unless the disk was full, on a
// new connection when the store's file opens again as the same store: a file system turned
// read-only under the old one keeps failing it, scan_store.h); meanwhile no new scans are
// taken (the bounded reader pushes back on the slaves, which keep their scans in their
// outboxes), heartbeats are still taken, queries are still answered, and the log says why
// every report period. The master never exits over it.
//
// Scans and heartbeats are read in the default partition and every robot's partition; one
// whose robot_id is not its writer's partition is dropped unseen (dds/robot_partition.h).
#include <chrono>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dds/endpoints.h"
#include "dds/matching.h"
#include "dds/robot_partition.h"
#include "mapping_worker.h"
#include "master_state.h"

namespace comap::master {

class IngestLoop {
 public:
  IngestLoop(const dds::Participant& participant, MasterState& state, MappingWorker& mapping,
             std::size_t batch);
  // Readers to wake the node's waitset.
  dds_entity_t scan_reader() const { return scans_.get(); }
  dds_entity_t status_reader() const { return status_.get(); }

  // One turn: at most one batch of scans, then the heartbeats; returns the scans taken.
  std::size_t turn();
  // Every few seconds: a progress line, and memory a flood left behind handed back.
  void housekeeping();

 private:
  static constexpr std::size_t kMaxKnownParticipants = 1024;  // caches beyond: cleared
  struct Batch {
    std::vector<IncomingScan> scans;
    std::vector<std::int64_t> published_ns;      // source timestamps
    std::vector<dds_instance_handle_t> writers;  // publication handles
  };
  std::size_t ingest_batch();
  // Stores the batch, hands it to mapping and acknowledges it; false when the store refused
  // it (then held_).
  bool store_and_acknowledge(Batch& batch);
  // Before a held batch is tried again: the store on a new connection, if it opens as the same.
  void reopen_store();
  // `writer`: the publication handle of the scan's writer (its sample info).
  void acknowledge(const IngestOutcome& outcome, dds_instance_handle_t writer);
  void write_ack(const comap_msg_ScanAck& ack);
  bool reaches(const dds_guid_t& participant);
  void take_status();
  void log_rejection(const IngestOutcome& outcome);
  // A sample whose robot_id is not its writer's robot partition: dropped, not acknowledged.
  void log_not_its_robot(const char* what, std::string_view robot_id);

  MasterState& state_;
  MappingWorker& mapping_;
  std::size_t batch_;
  dds::Reader<comap_msg_Scan> scans_;
  dds::Writer<comap_msg_ScanAck> acks_;
  dds::Reader<comap_msg_SlaveStatus> status_;
  // Whom each scan and status writer may speak for (its partition, dds/robot_partition.h).
  dds::WriterScopes scan_scopes_{scans_.get()};
  dds::WriterScopes status_scopes_{status_.get()};
  std::chrono::steady_clock::time_point last_report_ = std::chrono::steady_clock::now();
  std::uint64_t rejections_logged_ = 0, rejections_unlogged_ = 0;
  std::uint64_t taken_since_trim_ = 0;
  // Acks whose slave is not reached yet: up to 5 s each, 1024 at most.
  dds::HeldUntilMatched<comap_msg_ScanAck> pending_acks_{std::chrono::seconds(5), 1024};
  struct GuidLess {
    bool operator()(const dds_guid_t& a, const dds_guid_t& b) const {
      return std::memcmp(a.v, b.v, sizeof a.v) < 0;
    }
  };
  std::set<dds_guid_t, GuidLess> reached_;  // participants whose ack reader is matched
  std::set<dds_guid_t, GuidLess> not_reached_this_turn_;  // asked once per turn only
  std::map<dds_instance_handle_t, dds_guid_t> participant_of_writer_;
  // The batch the store refused, and when to try it again.
  std::optional<Batch> held_;
  std::chrono::steady_clock::time_point retry_at_, refusing_since_;
  std::chrono::steady_clock::duration retry_wait_{};
  std::uint64_t failed_attempts_ = 0;  // since the store last accepted a batch
  std::string store_error_;            // the last refusal's message
  StoreError::Cause held_cause_ = StoreError::Cause::other;  // the last refusal's cause
  std::uint64_t reopened_ = 0;  // new connections since the store last accepted a batch
  std::string reopen_error_;    // why the last one was not opened
};

}  // namespace comap::master
