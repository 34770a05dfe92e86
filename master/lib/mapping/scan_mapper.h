#pragma once
// The master's mapping back end: every stored scan is registered to the scans it overlaps,
// the pose graph over all scans is optimized, and the fused map follows the optimized poses.
//
// For each new scan (add):
//  1. the pose graph adds it with the slave's estimate and covariance; its starting pose is
//     the robot's corrected trajectory moved by the odometry (pose_graph.h);
//  2. its registration target (its own points, registration/registration_target.h) is built
//     once and kept for later scans;
//  3. it is registered (point-to-plane ICP, registration/point_to_plane_icp.h) to each of the
//     `neighbours` earlier scans of any robot within `overlap_radius` that overlap it most at
//     the graph's current poses (a wall between two stations: no overlap), seeded there; a
//     registration the gate refuses
//     (registration/prior_gate.h: not converged, too few inliers, degenerate, beyond the
//     slave's covariance) adds nothing and is counted by reason;
//  4. each accepted registration becomes a robust factor between the two scans, and the
//     graph is optimized;
//  5. the scan is to be fused at its optimized pose, and every earlier scan whose optimized
//     pose moved by more than `move_translation` / `move_rotation` since it was fused is to
//     be moved in the map (map::VoxelMap::move: only those scans). The mapper touches no
//     map: the caller applies MappedScan (apply_to_map), so the long part (registration,
//     optimization) runs while queries read the map and only the short part needs its lock.
// A restarted master restores each stored scan at the pose it was fused with (restore):
// those poses are held fixed (the registrations that led to them are not stored), and new
// scans register to them and are optimized as before.
// Graph nodes are sensor poses (T_world_sensor): registration works on sensor points, and the
// slave's covariance of T_world_robot is used for them (the sensor is rigidly mounted; the
// lever arm's effect on the covariance is left out).
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geometry/pose.h"
#include "map/scan_points.h"
#include "map/voxel_map.h"
#include "pose_graph/pose_graph.h"
#include "registration/prior_gate.h"
#include "registration/registration_options.h"
#include "registration/registration_target.h"

namespace comap::master {

struct ScanMapperOptions {
  int neighbours = 3;            // earlier scans each new scan is registered to
  double overlap_radius = 12.0;  // m between sensor positions: candidates
  // A candidate's overlap: the fraction of every `overlap_stride`-th point of the new scan
  // (at the graph's poses) with a point of the candidate within `overlap_distance`; the
  // candidates of most overlap, at least min_overlap, are registered to.
  int overlap_stride = 16;
  double overlap_distance = 0.5;  // m
  double min_overlap = 0.2;
  double move_translation = 0.001;  // m: a scan whose pose moved more is re-fused
  double move_rotation = 0.0002;    // rad
  PoseGraphOptions graph;
  registration::TargetOptions target;
  registration::RegistrationOptions registration;
  // No degeneracy gate: a registration that pins a direction only weakly (a corridor, a room
  // seen mostly as floor) says so in its information matrix, and the graph weighs it so.
  registration::GateOptions gate = [] {
    registration::GateOptions g;
    g.min_constraint_ratio = 0.0;
    return g;
  }();
};

// An earlier scan to move in the map.
struct ScanMove {
  PoseGraph::Node node = 0;
  Eigen::Isometry3d from = Eigen::Isometry3d::Identity(), to = Eigen::Isometry3d::Identity();
};

// What became of one scan.
struct MappedScan {
  PoseGraph::Node node = 0;
  Eigen::Isometry3d T_world_sensor_estimate = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();  // after optimization
  int registrations_tried = 0, registrations_applied = 0;
  std::map<std::string, int> refused;  // gate reason name -> count
  std::vector<ScanMove> moved;         // earlier scans to re-fuse at their new pose
  PoseGraphSummary graph;
};

class ScanMapper {
 public:
  explicit ScanMapper(const ScanMapperOptions& options = {});

  // A new scan: registered, optimized; the caller fuses it and moves the moved scans.
  MappedScan add(const std::string& robot_id, std::uint32_t seq, const map::ScanPoints& scan,
                 const Eigen::Isometry3d& T_world_sensor_estimate,
                 const geometry::Matrix6d& covariance);
  // A scan fused before a restart at T_world_sensor_fused: held there (no registration).
  PoseGraph::Node restore(const std::string& robot_id, std::uint32_t seq,
                          const map::ScanPoints& scan,
                          const Eigen::Isometry3d& T_world_sensor_estimate,
                          const geometry::Matrix6d& covariance,
                          const Eigen::Isometry3d& T_world_sensor_fused);

  const PoseGraph& graph() const { return graph_; }
  // The pose each scan is fused with right now.
  const Eigen::Isometry3d& fused_pose(PoseGraph::Node node) const { return fused_.at(node); }

 private:
  std::vector<PoseGraph::Node> overlapping_scans(const map::ScanPoints& scan,
                                                 PoseGraph::Node node) const;
  std::vector<ScanMove> moved_scans();

  ScanMapperOptions options_;
  PoseGraph graph_;
  std::vector<registration::RegistrationTarget> targets_;  // by node, sensor frame
  std::vector<Eigen::Isometry3d> fused_;                   // by node
};

// Applies `mapped` to `map`: `scan` at its pose, each moved scan (moved_points[k], the points
// of mapped.moved[k], read by the caller before it locks the map) from its old pose to its
// new one.
void apply_to_map(const MappedScan& mapped, const map::ScanPoints& scan,
                  const std::vector<map::ScanPoints>& moved_points, map::VoxelMap& map);

}  // namespace comap::master
