#include "wheel_odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "random.h"

namespace comap::sim {
namespace wheel_odometry_test {

constexpr double kDeg = M_PI / 180.0;

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

TEST(WheelOdometry, WithoutErrorsTheEstimateIsThePath) {
  WheelOdometryOptions exact;
  exact.translation_per_m = exact.yaw_deg_per_10m = exact.yaw_deg_per_90deg = 0.0;
  const std::vector<PlanarPose> path = {
      {0, 0, 0}, {3, 4, 1.0}, {3, 4, -2.0}, {-1, 2, 3.1}, {-1, 2, 0.2}};
  const auto odo = integrate_wheel_odometry(path, exact, 7);
  ASSERT_EQ(odo.size(), path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(odo[i].pose.x, path[i].x, 1e-9);
    EXPECT_NEAR(odo[i].pose.y, path[i].y, 1e-9);
    EXPECT_NEAR(wrap(odo[i].pose.yaw - path[i].yaw), 0.0, 1e-9);
    EXPECT_TRUE(odo[i].covariance.isZero(1e-15));
  }
  EXPECT_NEAR(odo.back().distance, 5.0 + std::hypot(4.0, 2.0), 1e-9);  // the last step: a turn
  EXPECT_EQ(integrate_wheel_odometry({}, exact, 1).size(), 0u);
}

TEST(WheelOdometry, TheStartIsExactAndTheSameSeedDriftsTheSame) {
  const std::vector<PlanarPose> path = {{1, 1, 0.3}, {6, 1, 0}, {6, 7, 1.5}};
  const WheelOdometryOptions o;
  const auto a = integrate_wheel_odometry(path, o, 42);
  const auto b = integrate_wheel_odometry(path, o, 42);
  const auto c = integrate_wheel_odometry(path, o, 43);
  EXPECT_DOUBLE_EQ(a[0].pose.x, 1.0);
  EXPECT_DOUBLE_EQ(a[0].pose.yaw, 0.3);
  EXPECT_DOUBLE_EQ(a[2].pose.x, b[2].pose.x);
  EXPECT_DOUBLE_EQ(a[2].pose.yaw, b[2].pose.yaw);
  EXPECT_NE(a[2].pose.x, c[2].pose.x);
  // The covariance only grows along the path.
  EXPECT_LT(a[1].covariance.trace(), a[2].covariance.trace());
  EXPECT_GT(a[1].covariance(2, 2), 0.0);
}

// Over many seeds the errors have the header's sigmas and the covariance predicts them.
TEST(WheelOdometry, ErrorsHaveTheDocumentedSigmasAndMatchTheCovariance) {
  const WheelOdometryOptions o;
  // A straight 10 m drive facing it (no turn), then a 90 deg turn in place.
  const std::vector<PlanarPose> path = {{0, 0, 0}, {10, 0, 0}, {10, 0, M_PI / 2}};
  const int n = 4000;
  Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
  double length2 = 0.0, yaw_drive2 = 0.0;
  for (int s = 0; s < n; ++s) {
    const auto odo = integrate_wheel_odometry(path, o, derive_seed(5, s));
    const Eigen::Vector3d e(odo[2].pose.x - 10.0, odo[2].pose.y, wrap(odo[2].pose.yaw - M_PI / 2));
    empirical += e * e.transpose();
    length2 += std::pow(odo[1].pose.x - 10.0, 2);
    yaw_drive2 += std::pow(wrap(odo[1].pose.yaw), 2);
  }
  empirical /= n;
  EXPECT_NEAR(std::sqrt(length2 / n), 0.2, 0.01);                        // 2 % of 10 m
  EXPECT_NEAR(std::sqrt(yaw_drive2 / n) / kDeg, 1.0, 0.05);              // 1 deg per 10 m
  EXPECT_NEAR(std::sqrt(empirical(2, 2)) / kDeg, std::sqrt(2.0), 0.07);  // + 1 deg per 90 deg
  const Eigen::Matrix3d predicted = integrate_wheel_odometry(path, o, 1)[2].covariance;
  for (int r = 0; r < 3; ++r) {
    SCOPED_TRACE(r);
    EXPECT_NEAR(empirical(r, r) / predicted(r, r), 1.0, 0.1);
  }
  // The heading drift bends the drive: lateral error d/2 * e_h, correlated with the yaw.
  EXPECT_NEAR(std::sqrt(predicted(1, 1)), 5.0 * 1.0 * kDeg, 1e-9);
  EXPECT_GT(predicted(1, 2), 0.0);
  EXPECT_NEAR(empirical(1, 2) / predicted(1, 2), 1.0, 0.1);
}

TEST(WheelOdometry, PoseCovarianceFillsXYYawAndIsNeverSingular) {
  WheelOdometryOptions o;
  Eigen::Matrix3d P;
  P << 4, 1, 2, 1, 5, 3, 2, 3, 6;
  const geometry::Matrix6d C = pose_covariance(P, o);
  EXPECT_DOUBLE_EQ(C(0, 0), 4 + o.floor_variance);
  EXPECT_DOUBLE_EQ(C(1, 5), 3);
  EXPECT_DOUBLE_EQ(C(5, 0), 2);
  EXPECT_DOUBLE_EQ(C(5, 5), 6 + o.floor_variance);
  EXPECT_DOUBLE_EQ(C(2, 2), o.floor_variance);
  EXPECT_DOUBLE_EQ(C(3, 4), 0.0);
  EXPECT_TRUE(C.isApprox(C.transpose()));
}

}  // namespace wheel_odometry_test
}  // namespace comap::sim
