#pragma once
// What the master's threads share (master_node.h): the fused map with the ingest step that
// feeds it, the slaves' heartbeats, the latency window, the landmark map and the counters
// that stats reports. Each part carries its own lock; none is held across a DDS call.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>

#include "landmark_mapper.h"
#include "map/voxel_map.h"
#include "scan_ingest.h"
#include "scan_store.h"
#include "scan_validator.h"
#include "slave_registry.h"
#include "time/latency_window.h"

namespace comap::master {

struct MasterCounters {
  std::atomic<std::uint64_t> scans_taken{0};
  std::atomic<std::uint64_t> rejected{0};
  std::atomic<std::uint64_t> acks_timed_out{0};
  std::atomic<std::uint64_t> requests{0};
  std::atomic<std::uint64_t> requests_failed{0};
  std::atomic<std::uint64_t> replies_timed_out{0};
  std::atomic<std::uint64_t> exports_refused{0};  // the export queue was full
  std::atomic<std::uint64_t> landmark_writes_timed_out{0};
  std::atomic<std::uint64_t> heartbeats{0};
  std::atomic<std::uint64_t> store_failures{0};  // batches the store refused (full, read-only)
  std::atomic<bool> store_refusing{false};       // a refused batch is held right now
  // Scans and heartbeats dropped: robot_id not the writer's robot partition.
  std::atomic<std::uint64_t> not_their_robot{0};
  // Stored and acknowledged, not fused yet (node/mapping_worker.h); and scans whose fusion
  // failed (left stored: a restart maps them).
  std::atomic<std::uint64_t> mapping_backlog{0};
  std::atomic<std::uint64_t> mapping_failures{0};
};

struct MasterState {
  // With `mapping`, every scan is registered and fused at its optimized pose (decode reads a
  // stored scan back); without it, at the pose its slave sent.
  MasterState(const std::string& store_path, ValidationLimits limits, double voxel_size,
              const std::optional<ScanMapperOptions>& mapping, ScanIngest::Decode decode,
              SlaveRegistryOptions slave_options)
      : store(store_path),
        mapping_store(store_path),
        map(voxel_size),
        ingest(make_ingest(store, mapping_store, limits, map, mapping, std::move(decode))),
        slaves(std::move(slave_options)),
        store_path(store_path) {}

  // The ingest thread's connection (stats also reads its rejection counters, under map_mutex);
  // the mapping thread's (node/mapping_worker.h); other threads open their own, and open it
  // again when store_generation changed.
  mutable ScanStore store;
  ScanStore mapping_store;
  // Counts the times the ingest put a new connection in place of `store` (ScanStore::reopen):
  // a connection opened before may be on a mount that failed and read a store that no longer
  // grows.
  std::atomic<std::uint64_t> store_generation{0};
  map::VoxelMap map;
  ScanIngest ingest;
  mutable std::shared_mutex map_mutex;  // map and ingest's counters: ingest writes, queries read

  SlaveRegistry slaves;
  mutable std::mutex slaves_mutex;

  LatencyWindow latency;               // publish to fused
  LatencyWindow ack_latency;           // publish to acknowledged
  LatencyWindow taken_to_ack_latency;  // taken from the reader to acknowledged (the store)
  mutable std::mutex latency_mutex;    // both

  // Set before the stereo thread starts and never replaced; thread-safe itself.
  std::unique_ptr<LandmarkMapper> landmarks;

  MasterCounters counters;
  const std::string store_path;

 private:
  static ScanIngest make_ingest(ScanStore& store, ScanStore& mapping_store,
                                const ValidationLimits& limits, map::VoxelMap& map,
                                const std::optional<ScanMapperOptions>& mapping,
                                ScanIngest::Decode decode) {
    if (mapping) return ScanIngest(store, mapping_store, limits, map, std::move(decode), *mapping);
    return ScanIngest(store, mapping_store, limits, map, std::move(decode));
  }
};

}  // namespace comap::master
