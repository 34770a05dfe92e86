#include "pose_error.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/pose.h"

namespace comap::sim {
namespace pose_error_test {

constexpr double kDeg = M_PI / 180.0;

TEST(AbsolutePoseError, TranslationAndRotationFiguresOfEveryPose) {
  std::vector<PosePair> pairs;
  // Errors 1..20 mm along x and 0.1..2.0 deg of yaw.
  for (int i = 1; i <= 20; ++i) {
    const Eigen::Isometry3d truth = geometry::planar_pose(i, 2.0, 0.0, 0.3 * i);
    pairs.push_back(
        {geometry::planar_pose(i + 0.001 * i, 2.0, 0.0, 0.3 * i + 0.1 * i * kDeg), truth});
  }
  const PoseErrors e = absolute_pose_error(pairs);
  EXPECT_EQ(e.poses, 20u);
  EXPECT_NEAR(e.translation.median, 0.0105, 1e-9);
  EXPECT_NEAR(e.translation.p95, 0.019, 1e-9);  // rank ceil(0.95 * 20) = 19
  EXPECT_NEAR(e.translation.max, 0.020, 1e-9);
  EXPECT_NEAR(e.rotation.median, 1.05 * kDeg, 1e-9);
  EXPECT_NEAR(e.rotation.max, 2.0 * kDeg, 1e-9);
}

TEST(AbsolutePoseError, NoPosesNoError) {
  const PoseErrors e = absolute_pose_error({});
  EXPECT_EQ(e.poses, 0u);
  EXPECT_EQ(e.translation.max, 0.0);
  const ErrorFigures one = error_figures({3.0});
  EXPECT_EQ(one.median, 3.0);
  EXPECT_EQ(one.p95, 3.0);
}

}  // namespace pose_error_test
}  // namespace comap::sim
