#pragma once
// Whether a registration result may be applied to a pose: the gate between registration
// (registration/point_to_plane_icp.h) and whoever corrects a scan's pose with it.
//
// In this order, a result is refused when
//  1. it did not converge                                      -> not_converged;
//  2. fewer than min_inliers source points matched, or fewer than min_inlier_ratio of them
//                                                              -> too_few_inliers;
//  3. the scene does not pin the translation down: the eigenvalues of the information's
//     translation block, lambda_min / lambda_max < min_constraint_ratio (a corridor, a lone
//     plane; the step was taken along the constrained directions only)  -> degenerate;
//  4. the prior covariance is not a finite symmetric positive definite 6x6 -> bad_prior;
//  5. the correction delta with T_result = (Exp(omega), v) * T_initial (registration_result.h:
//     omega = Log(R_result R_initial^T), v = t_result - Exp(omega) t_initial) is farther from
//     zero than the prior allows: its squared Mahalanobis distance
//         d^2 = delta^T Sigma_prior^-1 delta
//     exceeds the chi-square quantile of 6 degrees of freedom at the gate's probability
//     (default 16.81, 99 %)                                     -> correction_beyond_prior.
// Otherwise the result is applied (reason none).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>

#include "registration/registration_result.h"

namespace comap::master::registration {

enum class GateReason {
  none,  // applied
  not_converged,
  too_few_inliers,
  degenerate,
  bad_prior,
  correction_beyond_prior,
};

// The stable snake_case name ("not_converged", ...).
std::string_view gate_reason_name(GateReason reason);

struct GateOptions {
  int min_inliers = 100;
  double min_inlier_ratio = 0.3;
  double min_constraint_ratio = 0.01;
  double chi_square_threshold = 16.81;  // chi^2_6 at 99 %
};

struct GateDecision {
  bool applied = false;
  GateReason reason = GateReason::none;
  std::string detail;                // for the log: the numbers that decided
  double mahalanobis_squared = 0.0;  // d^2 of the correction (0 when not reached)
};

// The correction delta = (omega, v) from T_initial to T_result (step 5 above).
Eigen::Matrix<double, 6, 1> pose_correction(const Eigen::Isometry3d& T_initial,
                                            const Eigen::Isometry3d& T_result);

// Throws std::invalid_argument naming a field of `options` that makes no sense.
GateDecision gate_registration(const RegistrationResult& result, const Eigen::Isometry3d& T_initial,
                               const Eigen::Matrix<double, 6, 6>& prior_covariance,
                               const GateOptions& options = {});

}  // namespace comap::master::registration
