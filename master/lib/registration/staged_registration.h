#pragma once
// Coarse-to-fine registration in stages: point-to-plane ICP (registration/point_to_plane_icp.h)
// first with D_max held at each of `coarse_d_max` in turn, then with the fine options' own
// shrinking schedule (Zhang 1994) from the last stage's pose.
//
// Why stages: Zhang's rule alone lets D_max follow the median of the matched distances, which
// the floor and ceiling (always matched, always close) dominate, so it collapses within a few
// iterations; walls 0.3-0.8 m off (drift along a corridor) then stay beyond it and the result
// is a false minimum shifted along them. A stage of constant D_max (its kernel scale follows
// it: k = max(kernel_scale, kernel_scale_per_d_max * D_max)) first brings the walls within the
// fine stage's reach.
#include <Eigen/Geometry>
#include <vector>

#include "registration/prepared_source.h"
#include "registration/registration_options.h"
#include "registration/registration_result.h"
#include "registration/registration_target.h"

namespace comap::master::registration {

struct StagedRegistrationOptions {
  // Each in [fine.d_max_final, the target's search_cell_size]; empty: the fine stage alone.
  std::vector<double> coarse_d_max = {1.0, 0.5, 0.25};
  int coarse_iterations = 30;  // at most, per stage (a stage ends early when its steps vanish)
  RegistrationOptions fine;
};

// Throws std::invalid_argument naming the field that makes no sense.
void validate(const StagedRegistrationOptions& options);

// The fine stage's result (converged, inliers, fitness, information), with `iterations`
// counting every stage's steps. A coarse stage that loses its matches (fewer than
// fine.min_inliers) ends the registration: not converged, at the pose it reached.
RegistrationResult register_staged(const PreparedSource& source, const RegistrationTarget& target,
                                   const Eigen::Isometry3d& T_initial,
                                   const StagedRegistrationOptions& options);

}  // namespace comap::master::registration
