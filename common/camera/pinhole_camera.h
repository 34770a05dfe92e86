#pragma once
// The one pinhole camera model of comap (no distortion: images are rectified or undistorted
// before they reach the cores). Used by the slave's texturer, the master's stereo and the
// simulator's renderers alike.
//
// OpenCV camera frame: x right, y down, z forward (optical axis). Pixel (u, v) = (column,
// row) with integer values at pixel centres, so with the defaults the image centre is
// (319.5, 239.5).
#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace comap::camera {

struct PinholeCamera {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;

  // Pixel (u, v) of a point in the camera frame; the caller makes sure z > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_camera) const;
  // Unit ray through pixel (u, v), camera frame.
  Eigen::Vector3d ray(double u, double v) const;
  // True when uv lies on the image: -0.5 <= u < width - 0.5, likewise v (pixel areas).
  bool in_image(const Eigen::Vector2d& uv) const;
  cv::Matx33d K() const;
};

}  // namespace comap::camera
