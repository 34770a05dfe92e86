#pragma once
// The pose most landmark tests use: a level camera 1.2 m above the floor at the world origin,
// looking along world +x.
#include <Eigen/Geometry>

#include "camera/optical_frame.h"

namespace comap::master::landmarks {

inline Eigen::Isometry3d level_camera_pose(double height = 1.2) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = camera::R_body_optical();
  T.translation() = Eigen::Vector3d(0, 0, height);
  return T;
}

}  // namespace comap::master::landmarks
