#include "master_node.h"

#include <spdlog/spdlog.h>

#include "dds/bounded_string.h"
#include "dds/endpoints.h"
#include "dds/landmark_convert.h"
#include "dds/scan_convert.h"
#include "ingest_loop.h"
#include "map_report.h"
#include "mapping_worker.h"
#include "master_state.h"
#include "query_service.h"
#include "text/printable.h"

namespace comap::master {

namespace {

nlohmann::json latency_json(const LatencySummary& s) {
  if (s.count == 0) return nullptr;
  return {{"count", s.count},
          {"p50_ms", s.p50_s * 1e3},
          {"p99_ms", s.p99_s * 1e3},
          {"max_ms", s.max_s * 1e3}};
}

nlohmann::json slaves_json(const SlaveRegistry& registry) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [id, entry] : registry.slaves()) {
    const SlaveHeartbeat& h = entry.last;
    out[id] = {{"state", to_string(h.state)},      {"scans_sent", h.scans_sent},
               {"scans_pending", h.scans_pending}, {"battery", h.battery},
               {"position", h.position},           {"stamp_ns", h.stamp_ns}};
  }
  return out;
}

// What registration did and how far it moved each robot's scans from the poses sent.
nlohmann::json registration_json(const ScanIngest& ingest) {
  if (!ingest.registers()) return {{"enabled", false}};
  const MappingCounters& m = ingest.mapping_counters();
  nlohmann::json corrections = nlohmann::json::object();
  for (const auto& [robot, c] : ingest.corrections())
    corrections[robot] = {{"scans", c.scans},
                          {"last_mm", c.last_translation * 1e3},
                          {"last_deg", c.last_rotation_deg},
                          {"max_mm", c.max_translation * 1e3},
                          {"max_deg", c.max_rotation_deg}};
  return {{"enabled", true},
          {"tried", m.registrations_tried},
          {"applied", m.registrations_applied},
          {"refused", m.refused},
          {"scans_moved", m.scans_moved},
          {"restored", m.restored},
          {"unmapped", m.unmapped},
          {"poses_unsaved", ingest.poses_unsaved()},
          {"corrections", corrections}};
}

SlaveRegistryOptions slave_options(const MasterNodeOptions& o) {
  SlaveRegistryOptions slaves = o.slaves;
  slaves.allowed_robots = o.limits.allowed_robots;
  return slaves;
}

}  // namespace

struct MasterNode::Parts {
  Parts(const dds::Participant& participant, const MasterNodeOptions& o,
        std::function<nlohmann::json()> stats)
      : state(o.store_path, o.limits, o.voxel_size, o.mapping, dds::scan_from_cdr,
              slave_options(o)),
        mapping(state),
        ingest(participant, state, mapping, o.batch),
        queries(participant, state, std::move(stats), o.max_pending_exports),
        landmark_writer(participant, dds::latched_qos()) {}
  MasterState state;
  MappingWorker mapping;
  IngestLoop ingest;
  QueryService queries;
  dds::Writer<comap_msg_Landmark> landmark_writer;
};

MasterNode::MasterNode(const MasterNodeOptions& options)
    : participant_(options.domain),
      parts_(std::make_unique<Parts>(participant_, options, [this] { return stats(); })),
      waitset_(participant_) {
  MasterState& s = parts_->state;
  reloaded_ = s.ingest.reload();
  waitset_.attach_data(parts_->ingest.scan_reader());
  waitset_.attach_data(parts_->ingest.status_reader());
}

MasterNode::~MasterNode() {
  stop();
  if (stereo_thread_.joinable()) stereo_thread_.join();
}

void MasterNode::start_stereo(std::unique_ptr<LandmarkMapper> mapper,
                              std::unique_ptr<StereoSource> source) {
  parts_->state.landmarks = std::move(mapper);
  stereo_ = std::move(source);
  stereo_thread_ = std::thread([this] { map_landmarks(); });
}

void MasterNode::map_landmarks() {
  MasterState& s = parts_->state;
  try {
    std::uint64_t frames = 0;
    while (!stopping_) {
      auto frame = stereo_->next();
      if (!frame) break;
      for (const auto& patch : s.landmarks->process(*frame))
        if (!parts_->landmark_writer.try_write(dds::to_wire(patch)))
          ++s.counters.landmark_writes_timed_out;
      ++frames;
    }
    spdlog::info("stereo: {} frames, {}", frames, s.landmarks->stats().dump());
  } catch (const std::exception& e) {
    spdlog::error("stereo landmark mapping stopped: {}", text::escape_for_display(e.what()));
  }
}

void MasterNode::run() {
  parts_->mapping.start();
  parts_->queries.start();
  while (!stopping_) {
    waitset_.wait(0.5);
    // Drain what arrived; housekeeping keeps its period even while a flood never lets up.
    do {
      parts_->ingest.housekeeping();
    } while (!stopping_ && parts_->ingest.turn() > 0);
  }
  parts_->queries.stop();
  parts_->mapping.stop();
  // What the mapping thread fused since the last turn: a restart fuses those scans there.
  try {
    parts_->state.ingest.flush_poses();
  } catch (const std::exception& e) {
    spdlog::warn("the last fused poses were not stored: {}", text::escape_for_display(e.what()));
  }
  if (stereo_) stereo_->stop();
  if (stereo_thread_.joinable()) stereo_thread_.join();
}

void MasterNode::stop() {
  stopping_ = true;
  waitset_.wake();
  if (stereo_) stereo_->stop();
}

nlohmann::json MasterNode::stats() const {
  const MasterState& s = parts_->state;
  nlohmann::json stats;
  {
    std::shared_lock<std::shared_mutex> lock(s.map_mutex);
    // The rejection counters are the store's (they survive restarts); read on the ingest
    // connection under the map lock, which serializes it with the ingest.
    stats = map_stats(s.map, s.ingest.scans_per_robot(), s.store.rejections());
    stats["scan_features_per_class"] = s.ingest.features_per_class();
    stats["registration"] = registration_json(s.ingest);
  }
  {
    std::lock_guard<std::mutex> lock(s.latency_mutex);
    stats["latency_publish_to_fused"] = latency_json(s.latency.summary());
    stats["latency_publish_to_ack"] = latency_json(s.ack_latency.summary());
    stats["latency_taken_to_ack"] = latency_json(s.taken_to_ack_latency.summary());
  }
  {
    std::lock_guard<std::mutex> lock(s.slaves_mutex);
    stats["slaves"] = slaves_json(s.slaves);
    const SlaveRegistry::Counters& c = s.slaves.counters();
    stats["heartbeats_refused"] = c.refused;
    stats["slaves_expired"] = c.expired;
    stats["slaves_evicted"] = c.evicted;
  }
  stats["store"] = s.store_path;
  stats["landmarks"] = s.landmarks ? s.landmarks->stats() : nlohmann::json(nullptr);
  if (stereo_) stats["stereo"] = stereo_->stats();
  const MasterCounters& c = s.counters;
  stats["node"] = {{"scans_taken", c.scans_taken.load()},
                   {"acks_timed_out", c.acks_timed_out.load()},
                   {"requests", c.requests.load()},
                   {"requests_failed", c.requests_failed.load()},
                   {"replies_timed_out", c.replies_timed_out.load()},
                   {"exports_refused", c.exports_refused.load()},
                   {"landmark_writes_timed_out", c.landmark_writes_timed_out.load()},
                   {"heartbeats", c.heartbeats.load()},
                   {"store_failures", c.store_failures.load()},
                   {"store_writable", !c.store_refusing.load()},
                   {"not_their_robot", c.not_their_robot.load()},
                   {"mapping_backlog", c.mapping_backlog.load()},
                   {"mapping_failures", c.mapping_failures.load()}};
  return stats;
}

}  // namespace comap::master
