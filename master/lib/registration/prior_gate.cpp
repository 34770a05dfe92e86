#include "registration/prior_gate.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace comap::master::registration {
namespace {

GateDecision refuse(GateReason reason, const std::string& detail, double d2 = 0.0) {
  return {false, reason, std::string(gate_reason_name(reason)) + ": " + detail, d2};
}

}  // namespace

std::string_view gate_reason_name(GateReason reason) {
  switch (reason) {
    case GateReason::none:
      return "none";
    case GateReason::not_converged:
      return "not_converged";
    case GateReason::too_few_inliers:
      return "too_few_inliers";
    case GateReason::degenerate:
      return "degenerate";
    case GateReason::bad_prior:
      return "bad_prior";
    case GateReason::correction_beyond_prior:
      return "correction_beyond_prior";
  }
  return "unknown";
}

Eigen::Matrix<double, 6, 1> pose_correction(const Eigen::Isometry3d& T_initial,
                                            const Eigen::Isometry3d& T_result) {
  const Eigen::Matrix3d dR = T_result.linear() * T_initial.linear().transpose();
  const Eigen::AngleAxisd angle_axis(dR);
  Eigen::Matrix<double, 6, 1> delta;
  delta.head<3>() = angle_axis.angle() * angle_axis.axis();
  delta.tail<3>() = T_result.translation() - dR * T_initial.translation();
  return delta;
}

GateDecision gate_registration(const RegistrationResult& result, const Eigen::Isometry3d& T_initial,
                               const Eigen::Matrix<double, 6, 6>& prior_covariance,
                               const GateOptions& options) {
  if (options.min_inliers < 0)
    throw std::invalid_argument("gate options: min_inliers must be >= 0");
  if (!(options.min_inlier_ratio >= 0.0 && options.min_inlier_ratio <= 1.0))
    throw std::invalid_argument("gate options: min_inlier_ratio must be in [0, 1]");
  if (!(options.min_constraint_ratio >= 0.0 && options.min_constraint_ratio < 1.0))
    throw std::invalid_argument("gate options: min_constraint_ratio must be in [0, 1)");
  if (!(options.chi_square_threshold > 0.0 && std::isfinite(options.chi_square_threshold)))
    throw std::invalid_argument("gate options: chi_square_threshold must be finite and > 0");

  std::ostringstream why;
  if (!result.converged) {
    why << "after " << result.iterations << " iterations, " << result.inliers << " inliers";
    return refuse(GateReason::not_converged, why.str());
  }
  if (result.inliers < options.min_inliers || result.inlier_ratio < options.min_inlier_ratio) {
    why << result.inliers << " inliers (ratio " << result.inlier_ratio << "), need "
        << options.min_inliers << " and ratio " << options.min_inlier_ratio;
    return refuse(GateReason::too_few_inliers, why.str());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> translation(
      result.information.bottomRightCorner<3, 3>(), Eigen::EigenvaluesOnly);
  const Eigen::Vector3d lambda = translation.eigenvalues();
  const double ratio = lambda(2) > 0.0 ? lambda(0) / lambda(2) : 0.0;
  if (!(ratio >= options.min_constraint_ratio)) {
    why << "translation information eigenvalue ratio " << ratio << " < "
        << options.min_constraint_ratio;
    return refuse(GateReason::degenerate, why.str());
  }
  const bool symmetric = (prior_covariance - prior_covariance.transpose()).cwiseAbs().maxCoeff() <=
                         1e-9 * prior_covariance.cwiseAbs().maxCoeff();
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(prior_covariance);
  if (!prior_covariance.allFinite() || !symmetric || llt.info() != Eigen::Success) {
    return refuse(GateReason::bad_prior,
                  "the prior covariance is not finite symmetric positive definite");
  }
  const Eigen::Matrix<double, 6, 1> delta = pose_correction(T_initial, result.T_target_source);
  const double d2 = delta.dot(llt.solve(delta));
  if (!(d2 <= options.chi_square_threshold)) {
    why << "correction |omega| " << delta.head<3>().norm() << " rad, |v| " << delta.tail<3>().norm()
        << " m: Mahalanobis d^2 " << d2 << " > " << options.chi_square_threshold;
    return refuse(GateReason::correction_beyond_prior, why.str(), d2);
  }
  return {true, GateReason::none, "applied", d2};
}

}  // namespace comap::master::registration
