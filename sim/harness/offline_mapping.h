#pragma once
// The master's mapping without DDS: recorded scan logs fed through its ScanIngest (validate,
// store, register, optimize, fuse; master/lib/scan_ingest.h) in a fixed order, one log after
// the other and each log's scans in order, one scan per batch: what a master receives from
// slaves that replay one after the other (the drift test of tests/integration). Deterministic,
// so an evaluation of the result (comap-sim eval) is reproducible and fast to repeat.
// Reads no truth: the logs hold what the slaves sent.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mapping/scan_mapper.h"

namespace comap::sim {

struct OfflineMappingResult {
  std::size_t scans = 0, stored = 0;
  std::uint64_t registrations_tried = 0, registrations_applied = 0, scans_moved = 0;
  std::map<std::string, std::uint64_t> refused;
  std::vector<Eigen::Vector3f> map_points;  // the fused map's voxel centroids
  // The registrations of the pose graph: b's sensor frame in a's, as measured.
  struct Link {
    std::string robot_a, robot_b;
    std::uint32_t seq_a = 0, seq_b = 0;
    Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();
    bool active = false;
  };
  std::vector<Link> links;
};

// Maps `logs` into a new scan store at `store_path` (an existing file is replaced) with a
// map of `voxel_size`; without `mapping`, every scan is fused as its slave sent it.
OfflineMappingResult map_logs(const std::vector<std::string>& logs, const std::string& store_path,
                              double voxel_size,
                              const std::optional<master::ScanMapperOptions>& mapping);

}  // namespace comap::sim
