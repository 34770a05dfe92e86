#pragma once
// One rectified stereo pair as the master's cores take it: both colour images, the pair's
// camera model and the left camera's pose estimate (OpenCV camera frame) at the stamp of the
// exposure. Where it comes from (a camera driver on comap/stereo, an MCAP log, the simulator)
// does not matter to the cores.
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"

namespace comap::camera {

struct StereoFrame {
  cv::Mat left, right;  // CV_8UC3 BGR, rectified, of the camera's size
  StereoCamera camera;
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;  // the camera's frame counter: gaps are dropped frames
};

}  // namespace comap::camera
