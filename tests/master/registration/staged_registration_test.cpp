#include "registration/staged_registration.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "master/registration/synthetic_scene.h"
#include "registration/point_to_plane_icp.h"

namespace comap::master::registration {
namespace staged_registration_test {

using namespace testing;

// The mapper's fine stage: Zhang's schedule from 0.25 m.
RegistrationOptions fine_options() {
  RegistrationOptions fine;
  fine.d_max_initial = 0.25;
  return fine;
}

struct FarOffset {
  const char* name;
  double x, y, yaw;  // m, m, deg
};

class FarOffsetTest : public ::testing::TestWithParam<FarOffset> {};

// Seeds 0.45-0.7 m off (drift along a corridor): beyond the fine stage's 0.25 m reach, the
// fine stage alone ends in a false minimum; the stages of constant D_max bring the walls
// within it and the result recovers the offset.
TEST_P(FarOffsetTest, StagesRecoverWhatTheFineStageAloneMisses) {
  const FarOffset o = GetParam();
  std::mt19937 rng(99);
  const auto patches = room_patches();
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(patches, 120000, 0.01, rng));
  const Eigen::Isometry3d T_true = pose_from(o.x, o.y, 0.0, 0.0, 0.0, o.yaw);
  const PreparedSource source = PreparedSource::prepare(
      to_source_frame(sample_patches(patches, 48000, 0.01, rng), T_true), 0.10);

  StagedRegistrationOptions staged;
  staged.fine = fine_options();
  const RegistrationResult with_stages =
      register_staged(source, target, Eigen::Isometry3d::Identity(), staged);
  const RegistrationResult fine_only =
      register_scan(source, target, Eigen::Isometry3d::Identity(), staged.fine);
  const double staged_error = translation_error(with_stages.T_target_source, T_true);
  const double fine_error = translation_error(fine_only.T_target_source, T_true);
  std::printf("[ measured ] %s: staged %.2f mm %.4f deg (%d iterations), fine alone %.1f mm\n",
              o.name, staged_error * 1e3, rotation_error_deg(with_stages.T_target_source, T_true),
              with_stages.iterations, fine_error * 1e3);
  EXPECT_TRUE(with_stages.converged);
  EXPECT_LT(staged_error, 0.005);
  EXPECT_LT(rotation_error_deg(with_stages.T_target_source, T_true), 0.05);
  EXPECT_GT(fine_error, 0.05) << "the offset is within the fine stage's reach: no test of stages";
}

INSTANTIATE_TEST_SUITE_P(Offsets, FarOffsetTest,
                         ::testing::Values(FarOffset{"x70cm", 0.70, 0.0, 0.0},
                                           FarOffset{"y60cm_yaw4", 0.05, 0.60, 4.0},
                                           FarOffset{"xy50cm_yaw6", 0.40, 0.30, -6.0},
                                           FarOffset{"xy45cm_yaw5", 0.35, -0.30, -5.0}),
                         [](const ::testing::TestParamInfo<FarOffset>& info) {
                           return std::string(info.param.name);
                         });

TEST(StagedRegistration, NoStagesIsTheFineStage) {
  std::mt19937 rng(7);
  const auto patches = room_patches();
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(patches, 60000, 0.01, rng));
  const Eigen::Isometry3d T_true = pose_from(0.08, -0.05, 0.0, 0.0, 0.0, 2.0);
  const PreparedSource source = PreparedSource::prepare(
      to_source_frame(sample_patches(patches, 20000, 0.01, rng), T_true), 0.10);
  StagedRegistrationOptions none;
  none.coarse_d_max.clear();
  none.fine = fine_options();
  const RegistrationResult a = register_staged(source, target, Eigen::Isometry3d::Identity(), none);
  const RegistrationResult b =
      register_scan(source, target, Eigen::Isometry3d::Identity(), none.fine);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_TRUE(a.T_target_source.isApprox(b.T_target_source));
}

TEST(StagedRegistration, AStageThatLosesItsMatchesDoesNotConverge) {
  std::mt19937 rng(8);
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(room_patches(), 60000, 0.01, rng));
  // The source 30 m away: no stage finds a match.
  const PreparedSource source =
      PreparedSource::prepare(to_source_frame(sample_patches(room_patches(), 20000, 0.01, rng),
                                              pose_from(30.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
                              0.10);
  StagedRegistrationOptions staged;
  staged.fine = fine_options();
  const RegistrationResult r =
      register_staged(source, target, Eigen::Isometry3d::Identity(), staged);
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.inliers, staged.fine.min_inliers);
}

TEST(StagedRegistration, RejectsStagesThatMakeNoSense) {
  StagedRegistrationOptions below;
  below.coarse_d_max = {1.0, 0.05};  // below fine.d_max_final (0.10)
  EXPECT_THROW(validate(below), std::invalid_argument);
  StagedRegistrationOptions no_iterations;
  no_iterations.coarse_iterations = 0;
  EXPECT_THROW(validate(no_iterations), std::invalid_argument);
  StagedRegistrationOptions not_finite;
  not_finite.coarse_d_max = {std::nan("")};
  EXPECT_THROW(validate(not_finite), std::invalid_argument);
  EXPECT_NO_THROW(validate(StagedRegistrationOptions{}));
}

}  // namespace staged_registration_test
}  // namespace comap::master::registration
