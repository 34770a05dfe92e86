#include "registration/staged_registration.h"

#include <cmath>
#include <stdexcept>

#include "registration/point_to_plane_icp.h"

namespace comap::master::registration {

void validate(const StagedRegistrationOptions& options) {
  validate(options.fine);
  for (const double d : options.coarse_d_max)
    if (!(std::isfinite(d) && d >= options.fine.d_max_final))
      throw std::invalid_argument(
          "staged registration: every coarse_d_max stage must be a finite length >= "
          "fine.d_max_final");
  if (options.coarse_iterations < 1)
    throw std::invalid_argument("staged registration: coarse_iterations must be >= 1");
}

RegistrationResult register_staged(const PreparedSource& source, const RegistrationTarget& target,
                                   const Eigen::Isometry3d& T_initial,
                                   const StagedRegistrationOptions& options) {
  validate(options);
  Eigen::Isometry3d T = T_initial;
  int iterations = 0;
  for (const double d : options.coarse_d_max) {
    RegistrationOptions stage = options.fine;
    stage.d_max_initial = stage.d_max_final = d;  // Zhang's rule clamped to [d, d]: held
    stage.max_iterations = options.coarse_iterations;
    const RegistrationResult r = register_scan(source, target, T, stage);
    iterations += r.iterations;
    if (r.inliers < options.fine.min_inliers) {
      RegistrationResult lost = r;
      lost.converged = false;
      lost.iterations = iterations;
      return lost;
    }
    T = r.T_target_source;
  }
  RegistrationResult out = register_scan(source, target, T, options.fine);
  out.iterations += iterations;
  return out;
}

}  // namespace comap::master::registration
