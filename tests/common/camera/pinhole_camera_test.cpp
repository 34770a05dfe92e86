#include "camera/pinhole_camera.h"

#include <gtest/gtest.h>

#include "camera/stereo_camera.h"

namespace comap::camera {
namespace pinhole_camera_test {

TEST(PinholeCamera, ProjectAndRayRoundTrip) {
  const PinholeCamera cam;
  EXPECT_TRUE(cam.project({0, 0, 3}).isApprox(Eigen::Vector2d(319.5, 239.5)));
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0, 0), Eigen::Vector2d(639, 479),
                                    Eigen::Vector2d(100.25, 400.75), Eigen::Vector2d(319.5, 12)}) {
    const Eigen::Vector3d r = cam.ray(uv.x(), uv.y());
    EXPECT_NEAR(r.norm(), 1.0, 1e-12);
    EXPECT_GT(r.z(), 0.0);
    EXPECT_LT((cam.project(4.2 * r) - uv).norm(), 1e-9);
  }
  const Eigen::Vector3d p(0.7, -0.3, 2.5);
  EXPECT_LT((cam.ray(cam.project(p).x(), cam.project(p).y()) - p.normalized()).norm(), 1e-12);
  EXPECT_TRUE(cam.in_image({0, 0}));
  EXPECT_TRUE(cam.in_image({639.4, 479.4}));
  EXPECT_FALSE(cam.in_image({639.6, 10}));
  EXPECT_FALSE(cam.in_image({10, -0.6}));
  const cv::Matx33d K = cam.K();
  EXPECT_DOUBLE_EQ(K(0, 0), 525.0);
  EXPECT_DOUBLE_EQ(K(0, 2), 319.5);
  EXPECT_DOUBLE_EQ(K(1, 2), 239.5);
  EXPECT_DOUBLE_EQ(K(2, 2), 1.0);
}

TEST(StereoCamera, PointAndDisparityAgree) {
  StereoCamera cam;
  cam.baseline = 0.2;
  const double d = cam.disparity_at_depth(4.0);
  EXPECT_DOUBLE_EQ(d, 525.0 * 0.2 / 4.0);
  const Eigen::Vector3d p = cam.point(100.0, 50.0, d);
  EXPECT_NEAR(p.z(), 4.0, 1e-12);
  EXPECT_LT((cam.project(p) - Eigen::Vector2d(100.0, 50.0)).norm(), 1e-9);
}

}  // namespace pinhole_camera_test
}  // namespace comap::camera
