#pragma once
// Scan registration: point-to-plane ICP solved by Gauss-Newton on SE(3), robustified by a
// Geman-McClure kernel, its correspondence distance D_max shrinking coarse to fine after
// Zhang 1994 (registration/registration_options.h).
//
// Per iteration, with the pose T (initially T_initial):
//  1. each (downsampled) source point p goes to q = T p and is paired with its nearest target
//     point m (normal n) when |q - m| <= D_max (registration/registration_target.h);
//  2. residual r = n . (q - m); for the left perturbation delta = (omega, v) of
//     registration_result.h, q -> q + omega x q + v, so  dr/d delta = J = [(q x n)^T, n^T];
//  3. Gauss-Newton with IRLS weights w(r) = (k^2 / (k^2 + r^2))^2, the weights of the
//     Geman-McClure loss rho(r) = (k^2 r^2 / 2) / (k^2 + r^2):
//         H = sum w J^T J,   g = sum w J^T r,   H delta = -g,
//     solved in H's eigenbasis with directions whose eigenvalue is below 1e-9 of the largest
//     given no step (a degenerate scene does not wander along its null space);
//  4. T <- (Exp(omega), v) * T; D_max from the matched distances' mean, deviation and median
//     by Zhang's rule; the kernel scale k = max(kernel_scale, kernel_scale_per_d_max * D_max).
// It stops when a step moves less than translation_epsilon and rotation_epsilon and D_max
// has stopped shrinking (converged), after max_iterations, or when fewer than min_inliers
// points match (not converged). A last matching pass at the solution gives inliers,
// fitness, inlier_ratio and the information J^T W J / sigma^2, sigma = max(fitness,
// min_residual_sigma): the fit's own residual, so the information claims no more than the
// data's scatter about the planes supports (the kernel weights make it slightly optimistic
// where outliers remain).
//
// Why Geman-McClure: it redescends (an outlier's influence r w(r) falls as k^4 / r^3), so the
// 20 % clutter of a scan pulls far less than under Cauchy (influence falls only as 1 / r),
// while, unlike Tukey's biweight, no residual gets exactly zero weight, so a start whose
// residuals all exceed the scale still has a gradient; KISS-ICP (Vizzo et al. 2023) makes
// the same choice. Its non-convexity is tamed by tying k to D_max: wide while the schedule is
// coarse, narrow (kernel_scale, ~2 sigma of the range noise) at the end.
//
// Cost: a 6x6 rank-one update per matched source point per iteration, and a nearest-neighbour
// query for the points whose nearest target point may have changed since the last iteration
// (registration/correspondence_cache.h: in the late iterations, few); the allocations are the
// downsampled source (none with a PreparedSource), the distance buffer and the cache, once
// per call.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "registration/prepared_source.h"
#include "registration/registration_options.h"
#include "registration/registration_result.h"
#include "registration/registration_target.h"

namespace comap::master::registration {

// Registers `source_points` (source frame) to `target` (target frame) from T_initial.
// Throws std::invalid_argument for invalid options, or when d_max_initial exceeds the target's
// search_cell_size (the search could not see that far). An empty source or target gives a
// result with converged = false.
RegistrationResult register_scan(const std::vector<Eigen::Vector3f>& source_points,
                                 const RegistrationTarget& target,
                                 const Eigen::Isometry3d& T_initial,
                                 const RegistrationOptions& options = {});
// The same from a source downsampled once (registration/prepared_source.h), for a scan
// registered to several targets; its voxel size must be options.source_voxel_size (else
// std::invalid_argument).
RegistrationResult register_scan(const PreparedSource& source, const RegistrationTarget& target,
                                 const Eigen::Isometry3d& T_initial,
                                 const RegistrationOptions& options = {});

}  // namespace comap::master::registration
