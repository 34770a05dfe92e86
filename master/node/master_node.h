#pragma once
// The master as a DDS node: everything comap-master does between parsing its flags and
// exiting, in one object a test can run in its own process.
//
// Threads. The caller's thread runs the ingest loop (ingest_loop.h: scans in batches, stored
// and acknowledged, heartbeats, the fused poses written); the mapping thread registers and
// fuses the stored scans (mapping_worker.h); the query service answers comap/map_request on threads
// of its own (query_service.h); when a stereo source is given, the landmark mapping runs on one
// more thread and publishes every changed landmark on comap/landmarks (keep-last per
// landmark, so a reader that does not keep up never blocks it). stop() ends them all.
#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "dds/participant.h"
#include "dds/waitset.h"
#include "landmark_mapper.h"
#include "mapping/scan_mapper.h"
#include "scan_validator.h"
#include "slave_registry.h"
#include "stereo_source.h"

namespace comap::master {

struct MasterNodeOptions {
  dds::DomainOptions domain;
  std::string store_path = "comap-master.db";
  ValidationLimits limits;
  double voxel_size = 0.035;            // metres (map::VoxelMap::voxel_size_for(range noise))
  std::size_t batch = 32;               // scans per ingest transaction
  std::size_t max_pending_exports = 2;  // mesh exports waiting beyond the running one
  // Scan registration and the pose graph (mapping/scan_mapper.h); nullopt: every scan is
  // fused at the pose its slave sent.
  std::optional<ScanMapperOptions> mapping = ScanMapperOptions{};
  // The heartbeat table (slave_registry.h); its fleet is always limits.allowed_robots.
  SlaveRegistryOptions slaves;
};

class MasterNode {
 public:
  // Opens (or creates) the store, re-fuses every scan in it and joins the domain. Throws
  // StoreError or dds::DdsError naming what failed.
  explicit MasterNode(const MasterNodeOptions& options);
  ~MasterNode();
  MasterNode(const MasterNode&) = delete;
  MasterNode& operator=(const MasterNode&) = delete;

  std::uint64_t reloaded_scans() const { return reloaded_; }
  const dds::Participant& participant() const { return participant_; }

  // Starts mapping landmarks from `source` on a thread of its own.
  void start_stereo(std::unique_ptr<LandmarkMapper> mapper, std::unique_ptr<StereoSource> source);
  // Serves until stop(); returns after every thread has ended.
  void run();
  // From any thread (a signal watcher): run() returns soon after.
  void stop();

  // What comap-query stats shows (the JSON is documented in docs/architecture.md).
  nlohmann::json stats() const;

 private:
  void map_landmarks();

  struct Parts;
  dds::Participant participant_;
  std::unique_ptr<Parts> parts_;
  dds::WaitSet waitset_;
  std::uint64_t reloaded_ = 0;
  std::atomic<bool> stopping_{false};
  std::unique_ptr<StereoSource> stereo_;
  std::thread stereo_thread_;
};

}  // namespace comap::master
