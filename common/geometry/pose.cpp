#include "geometry/pose.h"

#include <cmath>

namespace comap::geometry {

bool is_rigid(const Eigen::Isometry3d& T, double tolerance) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > tolerance)
    return false;
  if (std::abs(R.determinant() - 1.0) > tolerance) return false;
  const Eigen::RowVector4d bottom = T.matrix().row(3);
  return (bottom - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= tolerance;
}

Eigen::Isometry3d planar_pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace comap::geometry
