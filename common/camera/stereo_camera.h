#pragma once
// A rectified stereo pair: both cameras share one pinhole model (identical intrinsics,
// parallel axes), the right one shifted by `baseline` along the left camera's x. A point at
// depth z then appears at disparity d = fx * baseline / z, on the same image row.
#include <Eigen/Core>

#include "camera/pinhole_camera.h"

namespace comap::camera {

struct StereoCamera : PinholeCamera {
  double baseline = 0.12;  // metres, right camera at +x

  StereoCamera() = default;
  StereoCamera(const PinholeCamera& camera, double baseline_m)
      : PinholeCamera(camera), baseline(baseline_m) {}

  // Left camera frame point of pixel (u, v) at disparity d (> 0).
  Eigen::Vector3d point(double u, double v, double d) const {
    const double z = fx * baseline / d;
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  double disparity_at_depth(double z) const { return fx * baseline / z; }
};

}  // namespace comap::camera
