#pragma once
// Rigid transforms named by frames: T_target_source maps source coordinates into target.
#include <Eigen/Geometry>

namespace comap::geometry {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// True when the linear part is a proper rotation (orthonormal, det +1) within tolerance and
// every entry is finite; a pose that fails this must not be applied to a scan.
bool is_rigid(const Eigen::Isometry3d& T, double tolerance = 1e-6);

// Rotation about z by yaw then translation: the planar robot poses of the simulator.
Eigen::Isometry3d planar_pose(double x, double y, double z, double yaw);

}  // namespace comap::geometry
