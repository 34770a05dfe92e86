#include "pose_graph/tangent_convention.h"

#include <gtest/gtest.h>

#include <random>

namespace comap::master {
namespace tangent_convention_test {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Isometry3d some_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(3.0, -1.5, 0.4);
  return T;
}

// The pose graph's residual of T against T_hat (pose_graph.h), without the weighting.
Vector6d graph_delta(const Eigen::Isometry3d& T_hat, const Eigen::Isometry3d& T) {
  Vector6d d;
  d.head<3>() = T.translation() - T_hat.translation();
  const Eigen::Quaterniond dq =
      Eigen::Quaterniond(T_hat.rotation()).conjugate() * Eigen::Quaterniond(T.rotation());
  d.tail<3>() = (dq.w() < 0 ? -2.0 : 2.0) * dq.vec();
  return d;
}

// The registration's perturbation (registration_result.h) applied to T_hat.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T_hat, const Vector6d& omega_v) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d omega = omega_v.head<3>();
  if (omega.norm() > 0)
    step.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  step.translation() = omega_v.tail<3>();
  return step * T_hat;
}

TEST(TangentConvention, TheJacobianMapsSmallRegistrationStepsOntoTheGraphResidual) {
  const Eigen::Isometry3d T_hat = some_pose();
  const geometry::Matrix6d J = graph_from_registration_jacobian(T_hat);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1e-4);
  for (int k = 0; k < 20; ++k) {
    Vector6d omega_v;
    for (int i = 0; i < 6; ++i) omega_v[i] = n(rng);
    const Vector6d expected = J * omega_v;
    const Vector6d actual = graph_delta(T_hat, perturbed(T_hat, omega_v));
    EXPECT_LT((actual - expected).norm(), 1e-3 * omega_v.norm()) << k;
  }
}

TEST(TangentConvention, InformationAndCovarianceStayInverseAcrossTheConventions) {
  const Eigen::Isometry3d T_hat = some_pose();
  geometry::Matrix6d A = geometry::Matrix6d::Random();
  const geometry::Matrix6d information = A * A.transpose() + geometry::Matrix6d::Identity();
  const geometry::Matrix6d graph_information =
      graph_information_from_registration(T_hat, information);
  const geometry::Matrix6d back =
      registration_covariance_from_graph(T_hat, graph_information.inverse());
  EXPECT_LT((back * information - geometry::Matrix6d::Identity()).norm(), 1e-9);
}

}  // namespace tangent_convention_test
}  // namespace comap::master
