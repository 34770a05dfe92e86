#include "registration/point_to_plane_icp.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "master/registration/synthetic_scene.h"
#include "registration/prior_gate.h"
#include "registration/registration_target.h"

namespace comap::master::registration {
namespace point_to_plane_icp_test {

using namespace testing;

struct Offset {
  const char* name;
  double x, y, z, roll, pitch, yaw;  // m, deg
};

class RoomOffsetTest : public ::testing::TestWithParam<Offset> {};

// A 48,000-point source of the room (its own samples, not the target's) seen from a pose
// `offset` away; registered from the identity it must recover the offset.
TEST_P(RoomOffsetTest, RecoversTheOffset) {
  const Offset o = GetParam();
  std::mt19937 rng(1234);
  const auto patches = room_patches();
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(patches, 120000, 0.01, rng));
  const Eigen::Isometry3d T_true = pose_from(o.x, o.y, o.z, o.roll, o.pitch, o.yaw);
  const auto source = to_source_frame(sample_patches(patches, 48000, 0.01, rng), T_true);

  const auto start = std::chrono::steady_clock::now();
  const RegistrationResult result =
      register_scan(source, target, Eigen::Isometry3d::Identity(), RegistrationOptions{});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const double dt = translation_error(result.T_target_source, T_true);
  const double dr = rotation_error_deg(result.T_target_source, T_true);
  std::printf(
      "[ measured ] %s: error %.2f mm %.4f deg, %d iterations, %d inliers, fitness "
      "%.2f mm, %.1f ms\n",
      o.name, dt * 1e3, dr, result.iterations, result.inliers, result.fitness * 1e3, ms);
  EXPECT_TRUE(result.converged);
  EXPECT_LT(dt, 0.005);
  EXPECT_LT(dr, 0.05);
  EXPECT_GT(result.inlier_ratio, 0.9);
}

INSTANTIATE_TEST_SUITE_P(Offsets, RoomOffsetTest,
                         ::testing::Values(Offset{"x10cm", 0.10, 0, 0, 0, 0, 0},
                                           Offset{"xy_yaw3", 0.20, -0.10, 0.05, 0, 0, 3},
                                           Offset{"all6", -0.15, 0.20, -0.05, 2, -2, -5},
                                           Offset{"diag25cm_yaw6", 0.18, 0.18, 0.0, 0, 0, 6},
                                           Offset{"tilt", 0.05, -0.05, 0.10, -4, 3, 1}),
                         [](const ::testing::TestParamInfo<Offset>& info) {
                           return std::string(info.param.name);
                         });

// 20 % of the source replaced by random points in the room's volume.
TEST(PointToPlaneIcp, ToleratesTwentyPercentOutliers) {
  std::mt19937 rng(99);
  const auto patches = room_patches();
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(patches, 120000, 0.01, rng));
  const Eigen::Isometry3d T_true = pose_from(0.15, -0.1, 0.03, 1, -1, 4);
  auto world = sample_patches(patches, 48000, 0.01, rng);
  add_outliers(world, 0.2, {0, 0, 0}, {6, 5, 2.5}, rng);
  const auto source = to_source_frame(world, T_true);
  const RegistrationResult result = register_scan(source, target, Eigen::Isometry3d::Identity());
  const double dt = translation_error(result.T_target_source, T_true);
  const double dr = rotation_error_deg(result.T_target_source, T_true);
  std::printf("[ measured ] 20%% outliers: error %.2f mm %.4f deg, inlier ratio %.2f\n", dt * 1e3,
              dr, result.inlier_ratio);
  EXPECT_TRUE(result.converged);
  EXPECT_LT(dt, 0.005);
  EXPECT_LT(dr, 0.05);
  EXPECT_LT(result.inlier_ratio, 0.95);  // the outliers are seen as such, mostly
}

// A featureless corridor and a start 2 m off along it: nothing can tell where along the
// corridor the scan was taken, so the result must not be applied.
TEST(PointToPlaneIcp, HopelessCorridorStartIsNotApplied) {
  std::mt19937 rng(7);
  const auto patches = corridor_patches();
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(patches, 120000, 0.01, rng));
  // Truth: the scan was taken 2 m further along x than the start claims (and only a middle
  // stretch of the corridor is in it).
  std::vector<Patch> seen = patches;
  for (Patch& p : seen) {
    p.corner.x() = 6.0;
    p.u.x() = 8.0;
  }
  const Eigen::Isometry3d T_true = pose_from(2.0, 0, 0, 0, 0, 0);
  const auto source = to_source_frame(sample_patches(seen, 48000, 0.01, rng), T_true);
  const Eigen::Isometry3d T_initial = Eigen::Isometry3d::Identity();
  const RegistrationResult result = register_scan(source, target, T_initial);
  const Eigen::Matrix<double, 6, 6> prior =
      Eigen::Matrix<double, 6, 1>(0.05, 0.05, 0.05, 1.0, 1.0, 1.0).asDiagonal();
  const GateDecision decision = gate_registration(result, T_initial, prior);
  std::printf("[ measured ] corridor: converged %d, error %.3f m, gate: %s\n", result.converged,
              translation_error(result.T_target_source, T_true), decision.detail.c_str());
  EXPECT_GT(translation_error(result.T_target_source, T_true), 1.0);  // truly hopeless
  EXPECT_TRUE(!result.converged || !decision.applied);
}

TEST(PointToPlaneIcp, EmptyInputsDoNotConverge) {
  std::mt19937 rng(3);
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(room_patches(), 20000, 0.01, rng));
  EXPECT_FALSE(register_scan(std::vector<Eigen::Vector3f>{}, target, Eigen::Isometry3d::Identity())
                   .converged);
  EXPECT_FALSE(register_scan(PreparedSource::prepare({}, RegistrationOptions{}.source_voxel_size),
                             target, Eigen::Isometry3d::Identity())
                   .converged);
  const auto source = sample_patches(room_patches(), 5000, 0.01, rng);
  EXPECT_FALSE(
      register_scan(source, RegistrationTarget{}, Eigen::Isometry3d::Identity()).converged);
}

TEST(PointToPlaneIcp, RefusesAScheduleWiderThanTheSearch) {
  std::mt19937 rng(3);
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(room_patches(), 20000, 0.01, rng));
  RegistrationOptions options;
  options.d_max_initial = 2.0 * target.options().search_cell_size;
  EXPECT_THROW(register_scan(sample_patches(room_patches(), 1000, 0.01, rng), target,
                             Eigen::Isometry3d::Identity(), options),
               std::invalid_argument);
}

// A source downsampled once (PreparedSource) registers as the raw points do; one prepared at
// another voxel size is refused. The search margin changes which searches are skipped, not
// the answers: without it the result is the same.
TEST(PointToPlaneIcp, APreparedSourceAndTheSearchMarginLeaveTheResultAsItIs) {
  std::mt19937 rng(21);
  const auto patches = room_patches();
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(patches, 60000, 0.01, rng));
  const Eigen::Isometry3d T_true = pose_from(0.1, 0.05, -0.02, 0, 1, 3);
  const auto source = to_source_frame(sample_patches(patches, 20000, 0.01, rng), T_true);
  const RegistrationOptions options;
  const RegistrationResult raw = register_scan(source, target, Eigen::Isometry3d::Identity());
  const PreparedSource prepared = PreparedSource::prepare(source, options.source_voxel_size);
  EXPECT_LT(prepared.size(), source.size());
  const RegistrationResult once = register_scan(prepared, target, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(raw.converged);
  EXPECT_EQ(raw.iterations, once.iterations);
  EXPECT_EQ(raw.inliers, once.inliers);
  EXPECT_TRUE(raw.T_target_source.isApprox(once.T_target_source, 1e-12));
  RegistrationOptions no_margin;
  no_margin.search_margin = 0.0;
  const RegistrationResult plain =
      register_scan(prepared, target, Eigen::Isometry3d::Identity(), no_margin);
  EXPECT_EQ(raw.iterations, plain.iterations);
  EXPECT_EQ(raw.inliers, plain.inliers);
  EXPECT_LT(translation_error(raw.T_target_source, plain.T_target_source), 1e-6);
  EXPECT_LT(rotation_error_deg(raw.T_target_source, plain.T_target_source), 1e-5);
  RegistrationOptions other;
  other.source_voxel_size = 0.2;
  EXPECT_THROW(register_scan(prepared, target, Eigen::Isometry3d::Identity(), other),
               std::invalid_argument);
  EXPECT_THROW(PreparedSource::prepare(source, -1.0), std::invalid_argument);
}

}  // namespace point_to_plane_icp_test
}  // namespace comap::master::registration
