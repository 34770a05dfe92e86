#pragma once
// What one registration (registration/point_to_plane_icp.h) hands back.
//
// Tangent space. Corrections and the information matrix use delta = (omega, v) in R^6,
// rotation first, in the target frame, applied on the left:
//     T <- (Exp(omega), v) * T,  i.e.  R <- Exp(omega) R,  t <- Exp(omega) t + v.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace comap::master::registration {

struct RegistrationResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool converged = false;
  int iterations = 0;         // Gauss-Newton steps taken
  int inliers = 0;            // source points matched within the final D_max at the solution
  double fitness = 0.0;       // inlier RMS point-to-plane residual at the solution, m
  double inlier_ratio = 0.0;  // inliers / (downsampled) source points
  double d_max = 0.0;         // the correspondence distance the schedule ended at, m
  // J^T W J / sigma^2 at the solution, in the tangent space above (rotation first), with W the
  // kernel weights and sigma = max(fitness, RegistrationOptions::min_residual_sigma).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

}  // namespace comap::master::registration
