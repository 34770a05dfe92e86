// The floor fitted in a synthetic disparity of a flat floor (and a wall) corrects a pose that
// is pitched, rolled and lifted.
#include "landmarks/floor_from_stereo.h"

#include <gtest/gtest.h>

#include <cmath>

namespace comap::master::landmarks {
namespace floor_from_stereo_test {

// A level camera 1.2 m above the floor looking along world x (camera z = world x, camera
// x = world -y, camera y = world -z), a wall 5 m ahead.
Eigen::Isometry3d level_camera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0, 0, 1.2);
  return T;
}

cv::Mat disparity_of(const camera::StereoCamera& cam, const Eigen::Isometry3d& T) {
  cv::Mat d(cam.height, cam.width, CV_32F, cv::Scalar(-1));
  const Eigen::Vector3d o = T.translation();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray_c((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const Eigen::Vector3d r = T.linear() * ray_c;
      double t = 1e9;
      if (r.z() < -1e-9) t = -o.z() / r.z();                     // the floor
      if (r.x() > 1e-9) t = std::min(t, (5.0 - o.x()) / r.x());  // the wall
      if (t < 1e8) d.at<float>(v, u) = static_cast<float>(cam.disparity_at_depth(t));
    }
  return d;
}

TEST(FloorFromStereo, FitCorrectsPitchRollAndHeight) {
  const camera::StereoCamera cam(camera::PinholeCamera{}, 0.12);
  const Eigen::Isometry3d truth = level_camera();
  const cv::Mat d = disparity_of(cam, truth);
  Eigen::Isometry3d given = truth;
  given.linear() = truth.linear() * Eigen::AngleAxisd(0.035, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ());
  given.translation().z() += 0.1;
  const FloorFit fit = fit_floor(d, cam, given, 0.0);
  ASSERT_TRUE(fit.ok) << fit.points << " points, " << fit.inliers << " inliers";
  EXPECT_NEAR(fit.camera_height, 1.2, 1e-3);
  const Eigen::Isometry3d fixed = pose_on_floor(given, fit, 0.0);
  EXPECT_NEAR(fixed.translation().z(), 1.2, 1e-3);
  const Eigen::Vector3d up = fixed.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = truth.linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up.dot(up_true))), 1e-3);
  // Yaw and the position on the floor stay the given ones.
  EXPECT_TRUE(fixed.translation().head<2>() == given.translation().head<2>());
}

TEST(FloorFromStereo, NoFloorSeenLeavesThePose) {
  const camera::StereoCamera cam(camera::PinholeCamera{}, 0.12);
  const cv::Mat d(cam.height, cam.width, CV_32F, cv::Scalar(-1));
  const FloorFit fit = fit_floor(d, cam, level_camera(), 0.0);
  EXPECT_FALSE(fit.ok);
  EXPECT_TRUE(pose_on_floor(level_camera(), fit, 0.0).isApprox(level_camera()));
}

}  // namespace floor_from_stereo_test
}  // namespace comap::master::landmarks
