// scan001 registered to scan000 of the 3DTK sample data (../shared/data/3dtk), from scan001's
// odometry (.pose), against slam6D's registration (the last line of scan001.frames, a
// reference, not ground truth). Both converted by the importer (slave/lib/import_3dtk.h).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "import_3dtk.h"
#include "master/registration/synthetic_scene.h"
#include "range/range_image.h"
#include "registration/alignment_residual.h"
#include "registration/point_to_plane_icp.h"
#include "registration/prior_gate.h"
#include "registration/registration_target.h"

namespace comap::master::registration {
namespace real_3dtk_test {

const std::string kDir = std::string(COMAP_SHARED_DATA) + "/3dtk";

// The scan's returns in its robot frame, metres.
std::vector<Eigen::Vector3f> robot_points(const slave::Scan3dtk& scan) {
  std::vector<Eigen::Vector3f> points = range::to_points(scan.image);
  const Eigen::Isometry3f T = scan.T_robot_sensor.cast<float>();
  for (Eigen::Vector3f& p : points) p = T * p;
  return points;
}

std::vector<Eigen::Vector3f> transformed(const std::vector<Eigen::Vector3f>& points,
                                         const Eigen::Isometry3d& T) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (const Eigen::Vector3f& p : points) out.push_back(Tf * p);
  return out;
}

TEST(Real3dtk, Scan001OntoScan000MatchesSlam6d) {
  for (const char* f : {"scan000.3d", "scan001.3d", "scan001.pose", "scan001.frames"})
    if (!std::filesystem::exists(kDir + "/" + f))
      GTEST_SKIP() << "3DTK sample data not found: " << kDir << "/" << f;
  const slave::Scan3dtk scan0 = slave::load_3dtk_scan(kDir + "/scan000.3d");
  const slave::Scan3dtk scan1 = slave::load_3dtk_scan(kDir + "/scan001.3d");
  ASSERT_TRUE(scan1.T_world_robot_odometry && scan1.T_world_robot_registered());
  const Eigen::Isometry3d T_world_robot0 =
      scan0.T_world_robot_registered().value_or(Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d T_initial = *scan1.T_world_robot_odometry;
  const Eigen::Isometry3d T_reference = *scan1.T_world_robot_registered();

  const auto target_points = transformed(robot_points(scan0), T_world_robot0);
  const auto source = robot_points(scan1);
  const auto t0 = std::chrono::steady_clock::now();
  const RegistrationTarget target = RegistrationTarget::build(target_points);
  const auto t1 = std::chrono::steady_clock::now();
  const RegistrationResult result = register_scan(source, target, T_initial);
  const auto t2 = std::chrono::steady_clock::now();
  using ms = std::chrono::duration<double, std::milli>;

  const double dt = testing::translation_error(result.T_target_source, T_reference);
  const double dr = testing::rotation_error_deg(result.T_target_source, T_reference);
  const double dt0 = testing::translation_error(T_initial, T_reference);
  const double dr0 = testing::rotation_error_deg(T_initial, T_reference);
  const float overlap_distance = 0.10f;
  const AlignmentResidual ours =
      alignment_residual(source, target, result.T_target_source, overlap_distance);
  const AlignmentResidual reference =
      alignment_residual(source, target, T_reference, overlap_distance);
  std::printf("[ measured ] %zu target points -> %zu with normals (%.1f ms), %zu source points\n",
              target_points.size(), target.size(), ms(t1 - t0).count(), source.size());
  std::printf("[ measured ] odometry vs slam6D: %.1f mm %.3f deg\n", dt0 * 1e3, dr0);
  std::printf(
      "[ measured ] comap vs slam6D: %.1f mm %.3f deg (%d iterations, %d inliers, "
      "ratio %.2f, %.1f ms)\n",
      dt * 1e3, dr, result.iterations, result.inliers, result.inlier_ratio, ms(t2 - t1).count());
  std::printf(
      "[ measured ] point-to-plane rms over the overlap (<= %.2f m): comap %.2f mm over "
      "%d points, slam6D %.2f mm over %d points\n",
      overlap_distance, ours.rms * 1e3, ours.overlap, reference.rms * 1e3, reference.overlap);
  EXPECT_TRUE(result.converged);
  EXPECT_LT(dt, 0.02);
  EXPECT_LT(dr, 0.5);
  EXPECT_LE(ours.rms, reference.rms);
  EXPECT_GE(ours.overlap, reference.overlap * 95 / 100);  // not bought by shedding overlap

  const Eigen::Matrix<double, 6, 6> prior =
      Eigen::Matrix<double, 6, 1>(0.0025, 0.0025, 0.0025, 0.01, 0.01, 0.01).asDiagonal();
  const GateDecision decision = gate_registration(result, T_initial, prior);
  std::printf("[ measured ] gate with a 10 cm / 2.9 deg prior: %s\n", decision.detail.c_str());
  EXPECT_TRUE(decision.applied) << decision.detail;
}

}  // namespace real_3dtk_test
}  // namespace comap::master::registration
