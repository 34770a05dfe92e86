#pragma once
// The master's ingest step (docs/architecture.md data flow), in two verbs:
//   store(): validate -> store durably. A batch is stored, with the counts of its rejected
//     scans, in one transaction, so an acknowledged scan is always on disk, a scan is fused at
//     most once (the store's key) and a batch that failed to store is retried whole. Returns
//     the outcomes to acknowledge and the stored scans to fuse, in the order they were taken.
//   fuse_stored(): read one stored scan back -> register and optimize (mapping/scan_mapper.h)
//     -> fuse. The master runs it on its own thread (node/mapping_worker.h), so acknowledging
//     never waits for mapping, however slow registration is or however many scans arrive.
// ingest() is the two in a row (offline mapping, tests).
//
// The pose each scan is fused with is stored too (scan_poses, by flush_poses()), so a
// restarted master fuses every scan where it was and answers the same map; a pose the store
// refuses is kept and written with the next. A scan stored but not fused yet when the master
// stopped has no pose: reload() maps it as new.
//
// Connections: store() and flush_poses() write on `store` (one writer, so the storing thread
// never waits for a transaction of the mapping thread); fuse_stored() and reload() read scans
// on `mapping_store` (its own SQLite connection to the same file, so the verbs may run on two
// threads; ScanStore is one connection per thread). Locking: both take the caller's map
// lock only to store, to change the map and to update what stats() reads; registration and
// optimization run without it, so queries are answered while a scan is registered.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "geometry/pose.h"
#include "map/scan_points.h"
#include "map/voxel_map.h"
#include "mapping/scan_mapper.h"
#include "scan/ack_status.h"
#include "scan/scan_record.h"
#include "scan_store.h"
#include "scan_validator.h"

namespace comap::master {

struct IncomingScan {
  scan::ScanRecord record;
  std::vector<std::uint8_t> payload;  // what gets stored (the scan's CDR bytes)
  std::optional<Stamp> received;      // the master's clock when it arrived (stamp check)
};

// A stored scan to fuse: its key, and when its slave published it (for the latency).
struct ScanToFuse {
  std::string robot_id;
  std::uint32_t seq = 0;
  std::int64_t published_ns = 0;  // the sample's source timestamp; 0 when not known
};

// fuse_stored() could not read its scan from the store (an I/O failure, or a connection that
// does not see it): nothing changed, and the same scan may be fused later, on the same
// connection or a reopened one.
class ScanNotRead : public StoreError {
 public:
  using StoreError::StoreError;
};

struct IngestOutcome {
  std::string robot_id;
  std::uint32_t seq = 0;
  scan::AckStatus status = scan::AckStatus::rejected;
  std::string reason;  // reject reason name, empty otherwise
  std::string detail;
};

// How far the master moved one robot's scans from the poses its slave sent.
struct PoseCorrection {
  std::size_t scans = 0;
  double last_translation = 0, last_rotation_deg = 0;  // its latest scan
  double max_translation = 0, max_rotation_deg = 0;    // metres, degrees
};

// What registration did, for stats.
struct MappingCounters {
  std::uint64_t registrations_tried = 0, registrations_applied = 0, scans_moved = 0;
  std::uint64_t restored = 0;  // scans fused at their stored pose at start
  std::uint64_t unmapped = 0;  // fused as sent: older than their robot's last mapped scan
  std::map<std::string, std::uint64_t> refused;  // gate reason -> count
};

class ScanIngest {
 public:
  // Turns a stored payload back into a scan.
  using Decode = std::function<scan::ScanRecord(const std::vector<std::uint8_t>&)>;
  // Returns the caller's lock on the map and on what stats() reads, held while it lives.
  using MapLock = std::function<std::unique_lock<std::shared_mutex>()>;

  // Fuses each scan at the pose its slave sent (no registration).
  ScanIngest(ScanStore& store, ScanStore& mapping_store, ValidationLimits limits,
             map::VoxelMap& map, Decode decode);
  // Registers each scan to the scans it overlaps and fuses it at its optimized pose.
  ScanIngest(ScanStore& store, ScanStore& mapping_store, ValidationLimits limits,
             map::VoxelMap& map, Decode decode, const ScanMapperOptions& mapping);
  ~ScanIngest();

  // Re-fuses everything already in the store, each scan at its stored pose (a restarted
  // master answers the same map); scans without one are mapped as if new. Returns the
  // number of scans fused. Call before store() and before any other thread reads.
  std::uint64_t reload();

  struct Stored {
    std::vector<IngestOutcome> outcomes;  // one per scan of the batch, in its order
    std::vector<ScanToFuse> to_fuse;      // the newly stored, in the order they were taken
  };
  // Validates and stores the batch (`published_ns`: each scan's source timestamp, or empty).
  // Throws StoreError when the batch could not be stored; then nothing of it was stored or
  // counted and the caller may retry the same batch.
  Stored store(const std::vector<IncomingScan>& batch,
               const std::vector<std::int64_t>& published_ns = {}, const MapLock& lock = {});
  // Reads one stored scan back from `mapping_store` and fuses it. Throws ScanNotRead when it
  // cannot be read (then nothing changed and it may be fused later).
  void fuse_stored(const ScanToFuse& scan, const MapLock& lock = {});
  // Writes the poses fused since the last call (on the storing thread); returns how many. A
  // refusal of the store keeps them for the next call.
  std::size_t flush_poses();
  // store(), fuse_stored() for each scan stored, flush_poses().
  std::vector<IngestOutcome> ingest(const std::vector<IncomingScan>& batch,
                                    const MapLock& lock = {});

  // Read under the map lock.
  std::uint64_t scans_fused() const { return scans_fused_; }
  const std::map<std::string, std::uint64_t>& scans_per_robot() const { return per_robot_; }
  // The slaves' geometric features (Alg. 1/2) that came with the fused scans, by class.
  const std::map<std::string, std::uint64_t>& features_per_class() const { return features_; }
  bool registers() const { return mapper_ != nullptr; }
  // Fused poses the store refused so far (a full disk); written with the next scan's.
  std::size_t poses_unsaved() const;  // locks its own mutex, not the map's
  // The mapping back end (nullptr without registration), for evaluation.
  const ScanMapper* mapper() const { return mapper_.get(); }
  const MappingCounters& mapping_counters() const { return mapping_; }
  std::map<std::string, PoseCorrection> corrections() const;

 private:
  void fuse(const scan::ScanRecord& record, const MapLock& lock);
  void count(const scan::ScanRecord& record);
  map::ScanPoints points_of(PoseGraph::Node node);
  // The correction of one node (fused vs sent), recorded for stats.
  void note_pose(PoseGraph::Node node, const Eigen::Isometry3d& T_world_sensor_fused);

  ScanStore& store_;          // store()'s connection
  ScanStore& mapping_store_;  // fuse_stored()'s and reload()'s
  ValidationLimits limits_;
  map::VoxelMap& map_;
  Decode decode_;
  std::unique_ptr<ScanMapper> mapper_;
  std::uint64_t scans_fused_ = 0;
  std::map<std::string, std::uint64_t> per_robot_;
  std::map<std::string, std::uint64_t> features_;
  MappingCounters mapping_;
  // By node: the robot, the sensor mount, the pose sent, and the correction (m, deg).
  struct NodeInfo {
    std::string robot_id;
    std::uint32_t seq = 0;
    Eigen::Isometry3d T_robot_sensor = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d T_world_sensor_sent = Eigen::Isometry3d::Identity();
    double translation = 0, rotation_deg = 0;
  };
  std::vector<NodeInfo> nodes_;
  // Fused by the mapping thread, written by the storing one: their own lock, so neither waits
  // for the map lock (held while a scan is fused) to hand them over.
  mutable std::mutex poses_mutex_;
  std::vector<StoredPose> unsaved_poses_;
};

}  // namespace comap::master
