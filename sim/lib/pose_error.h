#pragma once
// Absolute pose error (APE) of a trajectory: each estimated pose against its true pose, with
// no alignment (both are in the world frame: the master's start pose).
//
//   translation error = |t_estimate - t_truth|                       metres
//   rotation error    = angle of R_truth^T R_estimate (axis-angle)    radians
//
// and of each: the median, the 95th percentile (nearest rank, ceil(0.95 n)) and the maximum.
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace comap::sim {

struct PosePair {
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
};

struct ErrorFigures {
  double median = 0.0, p95 = 0.0, max = 0.0;
};

struct PoseErrors {
  std::size_t poses = 0;
  ErrorFigures translation;  // metres
  ErrorFigures rotation;     // radians
};

PoseErrors absolute_pose_error(const std::vector<PosePair>& pairs);

// Median, nearest-rank p95 and max of values (all 0 when empty).
ErrorFigures error_figures(std::vector<double> values);

}  // namespace comap::sim
