#pragma once
// The master's mapping back end: every stored scan is registered to the scans it overlaps,
// the pose graph over all scans is optimized, and the fused map follows the optimized poses.
//
// For each new scan (add):
//  1. the pose graph adds it with the slave's estimate and covariance; its starting pose is
//     the robot's corrected trajectory moved by the odometry (pose_graph.h);
//  2. its registration target (its own points, registration/registration_target.h) is built
//     once and kept for later scans;
//  3. it is registered (point-to-plane ICP in stages, registration/staged_registration.h) to
//     each of the `neighbours` scans of any robot within `overlap_radius` that overlap it most
//     at the graph's current poses (a wall between two stations: no overlap), seeded there:
//     its target's points (planar centroids, sensor frame) onto the other's target, first in
//     stages of constant D_max (`coarse_d_max`), then with Zhang's shrinking schedule; a
//     registration the gate refuses (registration/prior_gate.h: not converged, too few
//     inliers, beyond the slave's covariance) adds nothing and is counted by reason;
//  4. each accepted registration becomes a robust factor between the two scans (its
//     information matrix: a corridor pins only the directions it sees), and the graph is
//     optimized; then, at most `refine_rounds` times (loop closure, as in the global
//     relaxation of 6D SLAM, Borrmann et al. 2008): every registration whose two scans the
//     optimization moved relative to each other since it was measured is measured again from
//     the graph's relative pose (its factor replaced, or removed when the gate refuses it
//     now), every scan that moved looks for overlapping scans it is not linked to yet, and
//     the graph is optimized again;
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
#include <optional>
#include <string>
#include <vector>

#include "geometry/pose.h"
#include "map/scan_points.h"
#include "map/voxel_map.h"
#include "pose_graph/pose_graph.h"
#include "registration/prior_gate.h"
#include "registration/registration_options.h"
#include "registration/registration_target.h"
#include "registration/staged_registration.h"

namespace comap::master {

struct ScanMapperOptions {
  int neighbours = 3;            // scans each scan is registered to (when it is added, and
                                 // again when a later optimization moved it: loop closure)
  double overlap_radius = 12.0;  // m between sensor positions: candidates
  // A candidate's overlap: the fraction of every `overlap_stride`-th point of the new scan
  // (at the graph's poses) with a point of the candidate within `overlap_distance`; the
  // candidates of most overlap, at least min_overlap, are registered to.
  int overlap_stride = 16;
  double overlap_distance = 0.5;  // m
  double min_overlap = 0.2;
  double move_translation = 0.001;  // m: a scan whose pose moved more is re-fused
  double move_rotation = 0.0002;    // rad
  // Re-registration: a registration whose two scans' relative pose moved by more than this
  // since it was measured (the optimization corrected its seed) is measured again from the
  // relative pose now, and a scan that moved by more since its neighbours were chosen looks
  // for new overlapping scans (a loop closed). At most `refine_rounds` rounds of
  // re-registration and optimization per added scan, `max_registrations` registrations in all.
  double reregister_translation = 0.01;  // m
  double reregister_rotation = 0.002;    // rad
  int refine_rounds = 4;
  int max_registrations = 64;
  PoseGraphOptions graph;
  registration::TargetOptions target;
  // Coarse to fine in stages (registration/staged_registration.h: why): ICP first with D_max
  // held at each of `coarse_d_max` in turn, then with `registration`'s own shrinking schedule
  // from the last stage's pose.
  std::vector<double> coarse_d_max = {1.0, 0.5, 0.25};
  int coarse_iterations = 30;  // per stage
  // Points farther than this from their sensor (m; 0: all) take no part in registration, as
  // source or as target: far returns hit walls at grazing angles, where the range noise lies
  // along the surface and a few centimetres of it tilt the PCA normals; the near walls of an
  // overlapping pair already fix the pose. The map still fuses every point.
  double registration_max_range = 0.0;
  registration::RegistrationOptions registration = [] {
    registration::RegistrationOptions r;
    r.d_max_initial = 0.25;
    return r;
  }();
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
  // Every registration in the graph (a's target, b's points), for evaluation.
  struct Link {
    PoseGraph::Node a = 0, b = 0;
    Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // measured
    bool active = false;                                      // in the graph now
  };
  std::vector<Link> links() const;
  // The pose each scan is fused with right now.
  const Eigen::Isometry3d& fused_pose(PoseGraph::Node node) const { return fused_.at(node); }

 private:
  // The scan's registration target: its points within registration_max_range.
  registration::RegistrationTarget target_of(const map::ScanPoints& scan) const;
  // The node's target points downsampled as a registration source, made on first use and kept:
  // a scan registered to several others (its neighbours, again in refine rounds) is
  // downsampled once.
  const registration::PreparedSource& source_of(PoseGraph::Node node);
  struct Edge {
    PoseGraph::Node a = 0, b = 0;
    PoseGraph::Registration factor = 0;
    Eigen::Isometry3d seed = Eigen::Isometry3d::Identity();      // T_a_b it was measured from
    Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();  // T_a_b it measured
    bool active = false;
  };
  // Scans other than `node` and not yet linked to it that overlap it, most overlap first, at
  // most `limit`.
  std::vector<PoseGraph::Node> overlapping_scans(PoseGraph::Node node, std::size_t limit) const;
  // Registers b's points to a's target from the graph's relative pose; the gate decides.
  // Adds (edge < 0) or updates the link; returns whether it holds now.
  bool measure(PoseGraph::Node a, PoseGraph::Node b, long edge, MappedScan& out);
  // Rounds of re-registration and optimization after the graph moved (loop closure).
  void refine(MappedScan& out);
  std::vector<ScanMove> moved_scans();

  ScanMapperOptions options_;
  PoseGraph graph_;
  registration::StagedRegistrationOptions staged_;         // from options_: coarse stages, fine
  std::vector<registration::RegistrationTarget> targets_;  // by node, sensor frame
  std::vector<std::optional<registration::PreparedSource>> sources_;  // by node (source_of)
  std::vector<Eigen::Isometry3d> fused_;                              // by node
  std::vector<geometry::Matrix6d> covariance_;                        // by node: the slave's
  std::vector<bool> held_;                                            // by node
  std::vector<Eigen::Isometry3d> linked_at_;  // by node: its pose when it last chose neighbours
  std::vector<Edge> edges_;
  std::map<std::pair<PoseGraph::Node, PoseGraph::Node>, std::size_t> edge_of_;  // (min, max)
};

// Applies `mapped` to `map`: `scan` at its pose, each moved scan (moved_points[k], the points
// of mapped.moved[k], read by the caller before it locks the map) from its old pose to its
// new one.
void apply_to_map(const MappedScan& mapped, const map::ScanPoints& scan,
                  const std::vector<map::ScanPoints>& moved_points, map::VoxelMap& map);

}  // namespace comap::master
