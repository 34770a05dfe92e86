#include "scan_ingest.h"

#include <algorithm>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "geometry/angles.h"

namespace comap::master {

namespace {

std::unique_lock<std::shared_mutex> take(const ScanIngest::MapLock& lock) {
  return lock ? lock() : std::unique_lock<std::shared_mutex>();
}

}  // namespace

ScanIngest::ScanIngest(ScanStore& store, ScanStore& mapping_store, ValidationLimits limits,
                       map::VoxelMap& map, Decode decode)
    : store_(store),
      mapping_store_(mapping_store),
      limits_(std::move(limits)),
      map_(map),
      decode_(std::move(decode)) {
  if (!decode_) throw std::invalid_argument("scan ingest: needs a decoder of stored scans");
}

ScanIngest::ScanIngest(ScanStore& store, ScanStore& mapping_store, ValidationLimits limits,
                       map::VoxelMap& map, Decode decode, const ScanMapperOptions& mapping)
    : ScanIngest(store, mapping_store, std::move(limits), map, std::move(decode)) {
  mapper_ = std::make_unique<ScanMapper>(mapping);
}

ScanIngest::~ScanIngest() = default;

void ScanIngest::count(const scan::ScanRecord& record) {
  ++scans_fused_;
  ++per_robot_[record.robot_id];
  for (const auto& feature : record.features) ++features_[feature.feature_class];
}

map::ScanPoints ScanIngest::points_of(PoseGraph::Node node) {
  const NodeInfo& info = nodes_.at(node);
  const auto stored = mapping_store_.get(info.robot_id, info.seq);
  if (!stored)
    throw StoreError("scan store '" + mapping_store_.path() + "': scan " + info.robot_id + "#" +
                     std::to_string(info.seq) + " is mapped but no longer stored");
  return map::scan_points(decode_(stored->payload).image);
}

void ScanIngest::note_pose(PoseGraph::Node node, const Eigen::Isometry3d& T_world_sensor_fused) {
  NodeInfo& info = nodes_.at(node);
  const Eigen::Isometry3d d = info.T_world_sensor_sent.inverse() * T_world_sensor_fused;
  info.translation = d.translation().norm();
  info.rotation_deg = Eigen::AngleAxisd(d.rotation()).angle() / geometry::kDeg;
}

std::map<std::string, PoseCorrection> ScanIngest::corrections() const {
  std::map<std::string, PoseCorrection> out;
  for (const NodeInfo& info : nodes_) {
    PoseCorrection& c = out[info.robot_id];
    ++c.scans;
    c.last_translation = info.translation;
    c.last_rotation_deg = info.rotation_deg;
    c.max_translation = std::max(c.max_translation, info.translation);
    c.max_rotation_deg = std::max(c.max_rotation_deg, info.rotation_deg);
  }
  return out;
}

void ScanIngest::fuse(const scan::ScanRecord& record, const MapLock& lock) {
  const map::ScanPoints points = map::scan_points(record.image);
  auto fuse_as_sent = [&] {
    const auto guard = take(lock);
    map_.insert(points, record.T_world_sensor());
    count(record);
  };
  if (!mapper_) return fuse_as_sent();
  // Without the lock: registration, optimization, reading the moved scans back.
  MappedScan mapped;
  try {
    mapped = mapper_->add(record.robot_id, record.seq, points, record.T_world_sensor(),
                          record.pose_covariance);
  } catch (const std::invalid_argument&) {
    // Not mappable (a robot's scan older than its last mapped one): stored, so fused as sent.
    fuse_as_sent();
    const auto guard = take(lock);
    ++mapping_.unmapped;
    return;
  }
  std::vector<map::ScanPoints> moved_points;
  moved_points.reserve(mapped.moved.size());
  for (const ScanMove& m : mapped.moved) moved_points.push_back(points_of(m.node));
  std::vector<StoredPose> poses;
  {
    const auto guard = take(lock);
    nodes_.push_back({record.robot_id, record.seq, record.T_robot_sensor, record.T_world_sensor()});
    apply_to_map(mapped, points, moved_points, map_);
    note_pose(mapped.node, mapped.T_world_sensor);
    for (const ScanMove& m : mapped.moved) note_pose(m.node, m.to);
    count(record);
    mapping_.registrations_tried += mapped.registrations_tried;
    mapping_.registrations_applied += mapped.registrations_applied;
    mapping_.scans_moved += mapped.moved.size();
    for (const auto& [reason, n] : mapped.refused) mapping_.refused[reason] += n;
  }
  auto stored_pose = [&](PoseGraph::Node node, const Eigen::Isometry3d& T_world_sensor) {
    const NodeInfo& info = nodes_[node];
    return StoredPose{info.robot_id, info.seq, T_world_sensor * info.T_robot_sensor.inverse()};
  };
  poses.push_back(stored_pose(mapped.node, mapped.T_world_sensor));
  for (const ScanMove& m : mapped.moved) poses.push_back(stored_pose(m.node, m.to));
  // Written by flush_poses() on the storing thread: one writer to the store, so storing a
  // batch never waits for the mapping thread's transaction (nor the other way round).
  const std::lock_guard<std::mutex> guard(poses_mutex_);
  unsaved_poses_.insert(unsaved_poses_.end(), poses.begin(), poses.end());
}

std::size_t ScanIngest::poses_unsaved() const {
  const std::lock_guard<std::mutex> guard(poses_mutex_);
  return unsaved_poses_.size();
}

std::size_t ScanIngest::flush_poses() {
  std::vector<StoredPose> poses;
  {
    const std::lock_guard<std::mutex> guard(poses_mutex_);
    poses.swap(unsaved_poses_);
  }
  if (poses.empty()) return 0;
  try {
    store_.put_poses(poses);  // in order: a later pose of the same scan replaces an earlier
    return poses.size();
  } catch (const StoreError&) {
    // A pose that cannot be stored now (a full disk) is written with the next: the scans are
    // stored and fused already. Only a restart reads the poses, and it maps a scan without
    // one again. Kept before any newer poses of the same scans.
    const std::lock_guard<std::mutex> guard(poses_mutex_);
    unsaved_poses_.insert(unsaved_poses_.begin(), poses.begin(), poses.end());
    return 0;
  }
}

std::uint64_t ScanIngest::reload() {
  const ScanStore::PoseMap stored_poses =
      mapper_ ? mapping_store_.pose_map() : ScanStore::PoseMap{};
  // One scan at a time, as the store gives them. A scan without a stored pose (the tail of a
  // batch the master did not finish fusing) is mapped as if new after the others: mapping
  // reads the store again (moved scans' points) and writes poses, so not inside for_each.
  std::vector<scan::ScanRecord> unposed;
  std::uint64_t n = 0;
  mapping_store_.for_each([&](const StoredScan& stored) {
    ++n;
    scan::ScanRecord record = decode_(stored.payload);
    const auto pose = stored_poses.find({record.robot_id, record.seq});
    if (!mapper_) return fuse(record, {});
    if (pose == stored_poses.end()) return unposed.push_back(std::move(record));
    const map::ScanPoints points = map::scan_points(record.image);
    const Eigen::Isometry3d fused = pose->second * record.T_robot_sensor;
    const PoseGraph::Node node =
        mapper_->restore(record.robot_id, record.seq, points, record.T_world_sensor(),
                         record.pose_covariance, fused);
    nodes_.push_back({record.robot_id, record.seq, record.T_robot_sensor, record.T_world_sensor()});
    note_pose(node, fused);
    map_.insert(points, fused);
    count(record);
    ++mapping_.restored;
  });
  for (const scan::ScanRecord& record : unposed) fuse(record, {});
  flush_poses();
  return n;
}

ScanIngest::Stored ScanIngest::store(const std::vector<IncomingScan>& batch,
                                     const std::vector<std::int64_t>& published_ns,
                                     const MapLock& lock) {
  Stored out;
  out.outcomes.resize(batch.size());
  std::vector<StoredScan> to_store;
  std::vector<std::size_t> stored_index;  // batch position of each to_store entry
  to_store.reserve(batch.size());
  std::map<std::string, int> rejected;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto& record = batch[i].record;
    IngestOutcome& outcome = out.outcomes[i];
    outcome.robot_id = record.robot_id;
    outcome.seq = record.seq;
    if (const auto rejection = validate_scan(record, limits_, batch[i].received)) {
      outcome.status = scan::AckStatus::rejected;
      outcome.reason = std::string(reject_reason_name(rejection->reason));
      outcome.detail = rejection->detail;
      ++rejected[outcome.reason];
      continue;
    }
    // A copy: a batch the store refuses is stored again, whole.
    to_store.push_back(
        StoredScan{record.robot_id, record.seq, to_nanoseconds(record.stamp), batch[i].payload});
    stored_index.push_back(i);
  }
  // One transaction for the scans and the rejection counters: a failure leaves neither, so
  // the caller's retry of the batch stores it as if it came for the first time.
  std::vector<scan::AckStatus> results;
  {
    const auto guard = take(lock);
    results = store_.put_batch(to_store, rejected);
  }
  std::vector<std::size_t> to_fuse;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const std::size_t i = stored_index[k];
    if (results[k] == scan::AckStatus::duplicate) {
      out.outcomes[i].status = scan::AckStatus::duplicate;
      continue;
    }
    out.outcomes[i].status = scan::AckStatus::stored;
    to_fuse.push_back(i);
  }
  // In the order the scans were taken, not the order the robots' samples interleaved on the
  // way: the pose graph then sees the same sequence whatever the transport did within a batch
  // (ties: robot id, then seq, so the order is total).
  std::stable_sort(to_fuse.begin(), to_fuse.end(), [&](std::size_t a, std::size_t b) {
    const scan::ScanRecord &ra = batch[a].record, &rb = batch[b].record;
    return std::tie(ra.stamp, ra.robot_id, ra.seq) < std::tie(rb.stamp, rb.robot_id, rb.seq);
  });
  for (const std::size_t i : to_fuse)
    out.to_fuse.push_back({batch[i].record.robot_id, batch[i].record.seq,
                           i < published_ns.size() ? published_ns[i] : 0});
  return out;
}

void ScanIngest::fuse_stored(const ScanToFuse& scan, const MapLock& lock) {
  std::optional<StoredScan> stored;
  try {
    stored = mapping_store_.get(scan.robot_id, scan.seq);
  } catch (const StoreError& e) {
    throw ScanNotRead(e.what(), e.cause());
  }
  // Its batch was committed: a connection that does not see it is left on a store file that
  // was replaced (a failed mount opened again, scan_store.h reopen), not a scan that is gone.
  if (!stored)
    throw ScanNotRead("scan store '" + mapping_store_.path() + "': scan " + scan.robot_id + "#" +
                      std::to_string(scan.seq) + " was stored but this connection does not see it");
  fuse(decode_(stored->payload), lock);
}

std::vector<IngestOutcome> ScanIngest::ingest(const std::vector<IncomingScan>& batch,
                                              const MapLock& lock) {
  Stored stored = store(batch, {}, lock);
  for (const ScanToFuse& scan : stored.to_fuse) fuse_stored(scan, lock);
  flush_poses();
  return std::move(stored.outcomes);
}

}  // namespace comap::master
