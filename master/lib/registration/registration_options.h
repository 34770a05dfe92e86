#pragma once
// The knobs of scan registration (registration/point_to_plane_icp.h) and of the target it
// registers to (registration/registration_target.h), with their validation.
//
// The correspondence distance D_max follows Zhang's coarse-to-fine rule (Z. Zhang, "Iterative
// point matching for registration of free-form curves and surfaces", IJCV 13(2), 1994, the
// adaptive update of D_max from the statistics of the matched distances): with mean mu and
// standard deviation sigma of the distances of the pairs matched in one iteration and the
// data resolution xi,
//     mu <  xi   -> D_max = mu + 3 sigma   (registration is good)
//     mu <  3 xi -> D_max = mu + 2 sigma   (still good)
//     mu <  6 xi -> D_max = mu + sigma     (not too bad)
//     otherwise  -> D_max = xi_median      (bad: Zhang's median of the distances)
// here clamped to [d_max_final, the previous D_max], so it only shrinks, starting from
// d_max_initial.
#include <stdexcept>

namespace comap::master::registration {

// How a target's points and normals are built (RegistrationTarget::build).
struct TargetOptions {
  double point_spacing = 0.05;          // m: one centroid per voxel of this size
  double normal_radius = 0.20;          // m: neighbours within this radius give the PCA normal
  int min_normal_neighbours = 6;        // fewer: no normal, the point is dropped
  double max_surface_variation = 0.04;  // lambda_min / (lambda sum): above it (edge, clutter)
                                        // the point has no plane and is dropped
  // Two search levels: queries within fine_search_cell_size search every point in a hash of
  // that cell size (exact nearest neighbour); wider ones, up to search_cell_size, search one
  // point per voxel of coarse_point_spacing in a hash of search_cell_size (nearest of that
  // subset: the coarse stage needs a nearby plane, not the nearest point).
  double fine_search_cell_size = 0.2;  // m
  double search_cell_size = 1.0;       // m
  double coarse_point_spacing = 0.2;   // m
};

struct RegistrationOptions {
  // Source downsampling: one centroid per voxel of this size (0: every point).
  double source_voxel_size = 0.10;
  // Correspondence distance schedule (Zhang 1994, above). d_max_initial must not exceed the
  // target's search_cell_size (checked by register_scan).
  double d_max_initial = 1.0;
  double d_max_final = 0.10;
  double resolution = 0.05;  // xi: the data resolution of Zhang's rule, m
  // Geman-McClure kernel on the point-to-plane residual, scale k (m); it follows the schedule:
  // k = max(kernel_scale, kernel_scale_per_d_max * D_max).
  double kernel_scale = 0.02;
  double kernel_scale_per_d_max = 0.3;
  // Stop when one Gauss-Newton step moves less than both thresholds after D_max has stopped
  // shrinking, or after max_iterations (then converged = false).
  int max_iterations = 60;
  double translation_epsilon = 1e-4;  // m
  double rotation_epsilon = 1e-4;     // rad
  // Each nearest-neighbour search looks search_margin * D_max beyond D_max, so that a source
  // point whose answer cannot have changed skips its search in the next iterations
  // (registration/correspondence_cache.h). Speed only: the answers are the same.
  double search_margin = 0.25;
  // Fewer matched source points than this at any iteration: not converged.
  int min_inliers = 100;
  // The information matrix divides by sigma^2 with sigma = max(fitness, min_residual_sigma).
  double min_residual_sigma = 0.002;  // m
};

// Throws std::invalid_argument naming the first field that makes no sense.
void validate(const TargetOptions& options);
void validate(const RegistrationOptions& options);

}  // namespace comap::master::registration
