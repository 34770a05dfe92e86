#include "registration/prior_gate.h"

#include <gtest/gtest.h>

#include "master/registration/synthetic_scene.h"

namespace comap::master::registration {
namespace prior_gate_test {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A converged, well-constrained result 1 cm / 0.1 deg from the start.
RegistrationResult good_result(const Eigen::Isometry3d& T_initial) {
  RegistrationResult r;
  r.T_target_source = testing::pose_from(0.01, 0, 0, 0, 0, 0.1) * T_initial;
  r.converged = true;
  r.iterations = 8;
  r.inliers = 5000;
  r.inlier_ratio = 0.9;
  r.fitness = 0.004;
  r.information = Matrix6d::Identity() * 1e6;
  return r;
}

Matrix6d prior(double rotation_sigma, double translation_sigma) {
  Eigen::Matrix<double, 6, 1> s;
  s << rotation_sigma, rotation_sigma, rotation_sigma, translation_sigma, translation_sigma,
      translation_sigma;
  return s.cwiseAbs2().asDiagonal();
}

const Eigen::Isometry3d kStart = testing::pose_from(3, 2, 0, 0, 0, 30);

TEST(PriorGate, AppliesAGoodResult) {
  const GateDecision d = gate_registration(good_result(kStart), kStart, prior(0.05, 0.1));
  EXPECT_TRUE(d.applied) << d.detail;
  EXPECT_EQ(d.reason, GateReason::none);
  EXPECT_GT(d.mahalanobis_squared, 0.0);
}

TEST(PriorGate, NotConverged) {
  RegistrationResult r = good_result(kStart);
  r.converged = false;
  const GateDecision d = gate_registration(r, kStart, prior(0.05, 0.1));
  EXPECT_FALSE(d.applied);
  EXPECT_EQ(d.reason, GateReason::not_converged);
  EXPECT_NE(d.detail.find("not_converged"), std::string::npos);
}

TEST(PriorGate, TooFewInliers) {
  RegistrationResult r = good_result(kStart);
  r.inliers = 50;
  EXPECT_EQ(gate_registration(r, kStart, prior(0.05, 0.1)).reason, GateReason::too_few_inliers);
  r = good_result(kStart);
  r.inlier_ratio = 0.1;
  EXPECT_EQ(gate_registration(r, kStart, prior(0.05, 0.1)).reason, GateReason::too_few_inliers);
}

TEST(PriorGate, Degenerate) {
  RegistrationResult r = good_result(kStart);
  r.information(3, 3) = 1.0;  // x barely constrained
  const GateDecision d = gate_registration(r, kStart, prior(0.05, 0.1));
  EXPECT_FALSE(d.applied);
  EXPECT_EQ(d.reason, GateReason::degenerate);
}

TEST(PriorGate, BadPrior) {
  Matrix6d p = prior(0.05, 0.1);
  p(5, 5) = -1.0;
  EXPECT_EQ(gate_registration(good_result(kStart), kStart, p).reason, GateReason::bad_prior);
  p = prior(0.05, 0.1);
  p(0, 1) = 0.1;  // not symmetric
  EXPECT_EQ(gate_registration(good_result(kStart), kStart, p).reason, GateReason::bad_prior);
}

TEST(PriorGate, CorrectionBeyondPrior) {
  // 1 cm against a 2 mm prior: d^2 = 25 > 16.81 from the translation alone.
  const GateDecision d = gate_registration(good_result(kStart), kStart, prior(0.05, 0.002));
  EXPECT_FALSE(d.applied);
  EXPECT_EQ(d.reason, GateReason::correction_beyond_prior);
  EXPECT_GT(d.mahalanobis_squared, 16.81);
}

TEST(PriorGate, CorrectionIsTheLeftPerturbation) {
  const Eigen::Isometry3d delta = testing::pose_from(0.1, -0.2, 0.3, 1, 2, 3);
  const Eigen::Matrix<double, 6, 1> c = pose_correction(kStart, delta * kStart);
  EXPECT_NEAR(c.tail<3>().x(), 0.1, 1e-12);
  EXPECT_NEAR(c.tail<3>().y(), -0.2, 1e-12);
  EXPECT_NEAR(c.tail<3>().z(), 0.3, 1e-12);
  EXPECT_NEAR(c.head<3>().norm(), Eigen::AngleAxisd(delta.linear()).angle(), 1e-12);
}

TEST(PriorGate, ReasonNames) {
  EXPECT_EQ(gate_reason_name(GateReason::correction_beyond_prior), "correction_beyond_prior");
  EXPECT_EQ(gate_reason_name(GateReason::degenerate), "degenerate");
}

TEST(PriorGate, RefusesNonsenseOptions) {
  GateOptions o;
  o.chi_square_threshold = -1;
  EXPECT_THROW(gate_registration(good_result(kStart), kStart, prior(0.05, 0.1), o),
               std::invalid_argument);
}

}  // namespace prior_gate_test
}  // namespace comap::master::registration
