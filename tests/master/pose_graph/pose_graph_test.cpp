#include "pose_graph/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace comap::master {
namespace pose_graph_test {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d planar(double x, double y, double yaw) {
  return geometry::planar_pose(x, y, 0.0, yaw);
}

double yaw_of(const Eigen::Isometry3d& T) {
  return std::atan2(T.rotation()(1, 0), T.rotation()(0, 0));
}

geometry::Matrix6d diagonal(double sigma_t, double sigma_r) {
  geometry::Matrix6d c = geometry::Matrix6d::Zero();
  for (int i = 0; i < 3; ++i) c(i, i) = sigma_t * sigma_t;
  for (int i = 3; i < 6; ++i) c(i, i) = sigma_r * sigma_r;
  return c;
}

// A robot driving a square of 4 m sides, a scan every 2 m, whose odometry gains 0.5 degree
// of yaw error per scan: the truth, and the drifting estimates.
struct Trajectory {
  std::vector<Eigen::Isometry3d> truth, odometry;
};

Trajectory square_with_drift(const Eigen::Isometry3d& start, double yaw_drift_per_step) {
  Trajectory t;
  Eigen::Isometry3d truth = start, odom = start;
  for (int i = 0; i < 8; ++i) {
    t.truth.push_back(truth);
    t.odometry.push_back(odom);
    const Eigen::Isometry3d step = i % 2 == 1 ? planar(2.0, 0, M_PI / 2) : planar(2.0, 0, 0);
    truth = truth * step;
    odom = odom * step * planar(0, 0, yaw_drift_per_step);
  }
  return t;
}

geometry::Matrix6d registration_information() { return diagonal(0.005, 0.1 * kDeg).inverse(); }

TEST(PoseGraph, TheFirstScanOfARobotStaysAtItsEstimateAndOdometryChainsTheRest) {
  PoseGraph g;
  const auto t = square_with_drift(planar(1, 2, 0.3), 0.0);
  for (std::size_t i = 0; i < t.truth.size(); ++i)
    g.add_scan("r", static_cast<std::uint32_t>(i), t.odometry[i], diagonal(0.01 * (i + 1), 0.01));
  const auto s = g.optimize();
  ASSERT_TRUE(s.usable);
  EXPECT_EQ(s.anchors, 1u);
  EXPECT_EQ(s.odometry_factors, 7u);
  for (std::size_t i = 0; i < t.truth.size(); ++i)
    EXPECT_LT((g.pose(i).translation() - t.truth[i].translation()).norm(), 1e-6) << i;
}

TEST(PoseGraph, RegistrationsBetweenScansRemoveTheOdometryDrift) {
  PoseGraph g;
  // 0.3 degree of yaw error per 2 m step: what the default odometry model allows for (1
  // degree per 10 m and per 90 degrees turned), at its upper end.
  const auto t = square_with_drift(planar(0, 0, 0), 0.3 * kDeg);
  // Integrated odometry: the covariance grows with every step (a constant one would say each
  // estimate is a fix).
  for (std::size_t i = 0; i < t.truth.size(); ++i) {
    const double grown = std::sqrt(static_cast<double>(i) + 1.0);
    g.add_scan("r", static_cast<std::uint32_t>(i), t.odometry[i],
               diagonal(0.01 * grown, 0.01 * grown));
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise_t(0, 0.003), noise_r(0, 0.05 * kDeg);
  // Every scan registered to the next and the loop closed: the last to the first.
  double drift_before = 0;
  for (std::size_t i = 0; i < t.truth.size(); ++i) {
    const std::size_t j = (i + 1) % t.truth.size();
    const Eigen::Isometry3d measured =
        t.truth[i].inverse() * t.truth[j] * planar(noise_t(rng), noise_t(rng), noise_r(rng));
    g.add_registration(i, j, measured, registration_information());
    drift_before =
        std::max(drift_before, (t.odometry[i].translation() - t.truth[i].translation()).norm());
  }
  const auto s = g.optimize();
  ASSERT_TRUE(s.usable);
  EXPECT_LT(s.final_cost, s.initial_cost);
  double worst_t = 0, worst_yaw = 0;
  for (std::size_t i = 0; i < t.truth.size(); ++i) {
    worst_t = std::max(worst_t, (g.pose(i).translation() - t.truth[i].translation()).norm());
    worst_yaw = std::max(worst_yaw, std::abs(yaw_of(t.truth[i].inverse() * g.pose(i))));
  }
  std::printf("[ measured ] odometry drift up to %.1f mm; after the graph %.1f mm, %.3f deg\n",
              drift_before * 1e3, worst_t * 1e3, worst_yaw / kDeg);
  EXPECT_GT(drift_before, 0.08);  // the drift is real, or the test proves nothing
  EXPECT_LT(worst_t, 0.02) << "drift before " << drift_before;
  EXPECT_LT(worst_yaw, 0.2 * kDeg);
}

TEST(PoseGraph, OneWrongRegistrationCannotDragTheGraph) {
  PoseGraph g;
  const auto t = square_with_drift(planar(0, 0, 0), 0.0);
  for (std::size_t i = 0; i < t.truth.size(); ++i)
    g.add_scan("r", static_cast<std::uint32_t>(i), t.odometry[i], diagonal(0.01, 0.01));
  for (std::size_t i = 0; i + 1 < t.truth.size(); ++i)
    g.add_registration(i, i + 1, t.truth[i].inverse() * t.truth[i + 1], registration_information());
  // A false match: scan 3 believed 1 m and 10 degrees away from where scan 6 says it is.
  g.add_registration(3, 6, t.truth[3].inverse() * t.truth[6] * planar(1.0, 0, 10 * kDeg),
                     registration_information());
  ASSERT_TRUE(g.optimize().usable);
  for (std::size_t i = 0; i < t.truth.size(); ++i)
    EXPECT_LT((g.pose(i).translation() - t.truth[i].translation()).norm(), 0.03) << i;
}

// A registration measured again (from a better seed) replaces its factor: the graph follows
// the new measurement, not the old; a removed one no longer pulls.
TEST(PoseGraph, AReplacedRegistrationPullsWithItsNewMeasurementAndARemovedOneNotAtAll) {
  PoseGraph g;
  const auto t = square_with_drift(planar(0, 0, 0), 0.0);
  for (std::size_t i = 0; i < 2; ++i)  // a growing covariance: odometry, not a fix
    g.add_scan("r", static_cast<std::uint32_t>(i), t.odometry[i], diagonal(0.01 * (i + 1), 0.01));
  const Eigen::Isometry3d truth_01 = t.truth[0].inverse() * t.truth[1];
  // First measured 20 cm off (a false minimum), then right.
  const auto r = g.add_registration(0, 1, truth_01 * planar(0.2, 0, 0), registration_information());
  ASSERT_TRUE(g.optimize().usable);
  EXPECT_GT((g.pose(1).translation() - t.truth[1].translation()).norm(), 0.1);
  g.replace_registration(r, truth_01 * planar(0, 0.05, 0), registration_information());
  ASSERT_TRUE(g.optimize().usable);
  EXPECT_EQ(g.optimize().registration_factors, 1u);
  EXPECT_NEAR((g.pose(1).translation() - t.truth[1].translation()).norm(), 0.05, 0.005);
  g.remove_registration(r);
  ASSERT_TRUE(g.optimize().usable);
  EXPECT_EQ(g.optimize().registration_factors, 0u);
  EXPECT_LT((g.pose(1).translation() - t.truth[1].translation()).norm(), 1e-4)
      << "the odometry alone";
  EXPECT_THROW(g.replace_registration(r + 1, truth_01, registration_information()),
               std::invalid_argument);
  EXPECT_THROW(g.remove_registration(r + 1), std::invalid_argument);
}

TEST(PoseGraph, RegistrationsBetweenRobotsBringTheirTrajectoriesTogether) {
  PoseGraph g;
  // Two robots on the same square; the second starts 5 cm and 1 degree off in its belief, with
  // a loose anchor, the first with a tight one.
  const auto a = square_with_drift(planar(0, 0, 0), 0.0);
  const Eigen::Isometry3d believed_start = planar(0.05, -0.03, 1 * kDeg);
  for (std::size_t i = 0; i < a.truth.size(); ++i)
    g.add_scan("a", static_cast<std::uint32_t>(i), a.odometry[i], diagonal(0.002, 0.001));
  const auto b = square_with_drift(believed_start, 0.0);
  for (std::size_t i = 0; i < b.truth.size(); ++i)
    g.add_scan("b", static_cast<std::uint32_t>(i + 10), b.odometry[i], diagonal(0.2, 0.05));
  for (std::size_t i = 0; i < a.truth.size(); ++i)  // b's scan i is at a's scan i, truly
    g.add_registration(i, a.truth.size() + i, Eigen::Isometry3d::Identity(),
                       registration_information());
  ASSERT_TRUE(g.optimize().usable);
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    const auto T_b = g.pose(a.truth.size() + i);
    EXPECT_LT((T_b.translation() - a.truth[i].translation()).norm(), 0.005) << i;
    EXPECT_LT(std::abs(yaw_of(a.truth[i].inverse() * T_b)), 0.05 * kDeg) << i;
  }
  EXPECT_EQ(g.find("b", 13), static_cast<long>(a.truth.size() + 3));
  EXPECT_EQ(g.find("b", 3), -1);
}

TEST(PoseGraph, ANewScanStartsFromTheCorrectedTrajectory) {
  PoseGraph g;
  g.add_scan("r", 0, planar(0, 0, 0), diagonal(0.01, 0.01));
  g.add_scan("r", 1, planar(2, 0, 0), diagonal(0.02, 0.01));
  g.set_pose(1, planar(2, 0.5, 0));  // e.g. what the optimization made of it
  const auto n = g.add_scan("r", 2, planar(4, 0, 0), diagonal(0.03, 0.01));
  EXPECT_LT((g.pose(n).translation() - Eigen::Vector3d(4, 0.5, 0)).norm(), 1e-9);
  EXPECT_LT((g.estimate(n).translation() - Eigen::Vector3d(4, 0, 0)).norm(), 1e-9);
}

TEST(PoseGraph, AScanWhoseCovarianceDidNotGrowIsAFixAndAnchored) {
  PoseGraph g;
  g.add_scan("r", 0, planar(0, 0, 0), diagonal(0.01, 0.01));
  g.add_scan("r", 1, planar(2, 0, 0), diagonal(0.05, 0.01));  // odometry: grew
  EXPECT_EQ(g.optimize().anchors, 1u);
  g.add_scan("r", 2, planar(4, 0, 0), diagonal(0.01, 0.01));  // localized: shrank
  EXPECT_EQ(g.optimize().anchors, 2u);
  g.add_scan("r", 3, planar(6, 0, 0), diagonal(0.01, 0.01));  // localized again: the same
  EXPECT_EQ(g.optimize().anchors, 3u);
}

TEST(PoseGraph, RefusesWhatItCannotUse) {
  PoseGraph g;
  g.add_scan("r", 5, planar(0, 0, 0), diagonal(0.01, 0.01));
  EXPECT_THROW(g.add_scan("r", 5, planar(1, 0, 0), diagonal(0.01, 0.01)), std::invalid_argument);
  EXPECT_THROW(g.add_scan("r", 4, planar(1, 0, 0), diagonal(0.01, 0.01)), std::invalid_argument);
  Eigen::Isometry3d sheared = planar(1, 0, 0);
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW(g.add_scan("r", 6, sheared, diagonal(0.01, 0.01)), std::invalid_argument);
  geometry::Matrix6d nan_cov = diagonal(0.01, 0.01);
  nan_cov(0, 0) = std::nan("");
  EXPECT_THROW(g.add_scan("r", 7, planar(1, 0, 0), nan_cov), std::invalid_argument);
  g.add_scan("r", 8, planar(1, 0, 0), diagonal(0.01, 0.01));
  EXPECT_THROW(g.add_registration(0, 0, planar(0, 0, 0), registration_information()),
               std::invalid_argument);
  EXPECT_THROW(g.add_registration(0, 9, planar(0, 0, 0), registration_information()),
               std::invalid_argument);
  EXPECT_THROW(g.add_registration(0, 1, planar(0, 0, 0), -registration_information()),
               std::invalid_argument);
  PoseGraphOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(PoseGraph{bad}, std::invalid_argument);
}

}  // namespace pose_graph_test
}  // namespace comap::master
