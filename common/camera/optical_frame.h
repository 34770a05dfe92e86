#pragma once
// The rotation from a body frame (x forward, y left, z up: robots and the RoSi sensor) to the
// optical frame of a camera looking along the body's +x with its image upright (OpenCV
// convention: x right, y down, z forward). Its columns are the camera axes in body
// coordinates: camera x = body -y, camera y = body -z, camera z = body x.
#include <Eigen/Core>

namespace comap::camera {

inline Eigen::Matrix3d R_body_optical() {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

}  // namespace comap::camera
