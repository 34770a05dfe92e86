#pragma once
// The pose graph over every stored scan of every robot: the poses the map is fused with.
//
// Nodes: T_world_robot of each scan, first the slave's estimate (odometry, or a localization
// fix). Factors (Kuemmerle et al., g2o, 2011; the residual of Ceres' pose_graph_3d example):
//  - anchor: the first scan of each robot, and every scan whose estimate is a fix (its
//    covariance did not grow, options.fix_trace_ratio), is held to the slave's estimate with the
//    slave's covariance. Nothing else ties a robot to the world frame.
//  - odometry: consecutive scans of one robot keep the relative motion between the slave's
//    estimates, with the covariance the motion added (the difference of the slave's
//    covariances when it grew, else the options' wheel-odometry model).
//  - registration: two overlapping scans of any robots keep the relative pose a registration
//    measured, with its information matrix, under a Cauchy loss.
// For a factor between poses a and b with measurement T_ab the residual is
//   r = sqrt(I) [ R_a^T (p_b - p_a) - p_ab ;  2 vec(q_ab^-1 q_a^-1 q_b) ]
// (translation, then rotation, in a's frame: comap's covariance order x y z roll pitch yaw,
// the rotation part small-angle). An anchor is the same with a = the world.
//
// Incremental: scans and registrations are added as they arrive into one Ceres problem;
// optimize() starts from the current poses, so each call does only the work the new factors
// ask for. Poses are read back with pose().
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "geometry/pose.h"
#include "pose_graph/pose_graph_options.h"

namespace comap::master {

struct PoseGraphSummary {
  bool usable = false;  // Ceres returned a usable solution (poses were updated)
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  std::size_t nodes = 0, odometry_factors = 0, registration_factors = 0, anchors = 0;
};

class PoseGraph {
 public:
  using Node = std::size_t;

  explicit PoseGraph(const PoseGraphOptions& options = {});
  ~PoseGraph();
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;

  // A scan and the slave's estimate of its robot pose with the estimate's covariance (x y z
  // roll pitch yaw). Scans of one robot must come in increasing seq (std::invalid_argument);
  // the scan is linked by odometry to the robot's previous scan. Its pose starts as the
  // previous scan's optimized pose moved by the odometry, so a new scan lands where the
  // corrected trajectory leads, not where the raw drift left it.
  Node add_scan(const std::string& robot_id, std::uint32_t seq,
                const Eigen::Isometry3d& T_world_estimate, const geometry::Matrix6d& covariance);

  // Whether add_registration takes this information: finite, symmetric part positive definite.
  // A registration on a lone plane (a wall, the floor) pins three of the six directions and its
  // information is singular: such a result cannot be a factor of its own.
  static bool usable_information(const geometry::Matrix6d& information);

  // A registration between two scans: T_a_b maps robot frame b into robot frame a, with its
  // information matrix (translation then rotation, in a's frame). a != b, both known.
  // Returns the factor's handle (0, 1, 2, ... in the order they were added).
  using Registration = std::size_t;
  Registration add_registration(Node a, Node b, const Eigen::Isometry3d& T_a_b,
                                const geometry::Matrix6d& information);
  // The same two scans measured again (a registration seeded nearer the truth): the factor's
  // measurement and information are replaced; a and b stay.
  void replace_registration(Registration registration, const Eigen::Isometry3d& T_a_b,
                            const geometry::Matrix6d& information);
  // The registration no longer holds (measured again, it was refused): its factor leaves the
  // graph; replace_registration puts one back.
  void remove_registration(Registration registration);

  PoseGraphSummary optimize();

  Eigen::Isometry3d pose(Node node) const;
  // The slave's estimate the node was added with.
  const Eigen::Isometry3d& estimate(Node node) const;
  const std::string& robot_id(Node node) const;
  std::uint32_t seq(Node node) const;
  // The node of a scan, or -1 when unknown.
  long find(const std::string& robot_id, std::uint32_t seq) const;
  std::size_t size() const;
  // Sets a node's pose (e.g. restored from the store); factors are unchanged.
  void set_pose(Node node, const Eigen::Isometry3d& T_world_robot);
  // Holds a node's pose fixed from now on (optimize() leaves it where it is).
  void hold(Node node);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The whitened-residual covariance floor: sigma >= the options' minimums on every axis.
geometry::Matrix6d floored_covariance(const geometry::Matrix6d& covariance,
                                      const PoseGraphOptions& options);

}  // namespace comap::master
