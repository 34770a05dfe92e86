#include "registration/point_to_plane_icp.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "registration/correspondence_cache.h"
#include "registration/voxel_hash.h"

namespace comap::master::registration {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The normal equations of one matching pass at pose T.
struct Linearization {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  int matched = 0;
  double sum_distance = 0.0, sum_distance2 = 0.0;  // Euclidean pair distances
  double sum_residual2 = 0.0;                      // point-to-plane residuals
};

Linearization linearize(const std::vector<Eigen::Vector3f>& source,
                        const RegistrationTarget& target, const Eigen::Isometry3d& T, float d_max,
                        float margin, double kernel_scale, CorrespondenceCache& cache,
                        std::vector<float>& distances) {
  Linearization lin;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const double k2 = kernel_scale * kernel_scale;
  const auto& points = target.points();
  const auto& normals = target.normals();
  distances.clear();
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3f q = R * source[i] + t;
    float d2;
    const std::int32_t m = cache.nearest(target, i, q, d_max, margin, &d2);
    if (m < 0) continue;
    const Eigen::Vector3f& n = normals[m];
    const double r = n.dot(q - points[m]);
    const double w = k2 / (k2 + r * r);
    const double weight = w * w;
    Vector6d J;
    J.head<3>() = q.cross(n).cast<double>();
    J.tail<3>() = n.cast<double>();
    lin.H.noalias() += weight * J * J.transpose();
    lin.g.noalias() += (weight * r) * J;
    const double d = std::sqrt(static_cast<double>(d2));
    lin.sum_distance += d;
    lin.sum_distance2 += d * d;
    lin.sum_residual2 += r * r;
    distances.push_back(static_cast<float>(d));
    ++lin.matched;
  }
  return lin;
}

// H delta = -g in H's eigenbasis; near-null directions get no step.
Vector6d solve_step(const Matrix6d& H, const Vector6d& g) {
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver(H);
  const Vector6d lambda = solver.eigenvalues();
  const Matrix6d& V = solver.eigenvectors();
  const double floor = 1e-9 * lambda.maxCoeff();
  Vector6d along = V.transpose() * (-g);
  for (int i = 0; i < 6; ++i) along(i) = lambda(i) > floor ? along(i) / lambda(i) : 0.0;
  return V * along;
}

Eigen::Isometry3d apply_left(const Vector6d& delta, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d omega = delta.head<3>();
  const double angle = omega.norm();
  const Eigen::Matrix3d dR = angle > 0.0
                                 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                 : Eigen::Matrix3d::Identity();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = dR * T.linear();
  out.translation() = dR * T.translation() + delta.tail<3>();
  return out;
}

// Zhang 1994's adaptive D_max (registration_options.h), clamped to [d_final, d_current].
double next_d_max(const Linearization& lin, std::vector<float>& distances, double resolution,
                  double d_current, double d_final) {
  const double n = lin.matched;
  const double mean = lin.sum_distance / n;
  const double sigma = std::sqrt(std::max(0.0, lin.sum_distance2 / n - mean * mean));
  double d;
  if (mean < resolution)
    d = mean + 3.0 * sigma;
  else if (mean < 3.0 * resolution)
    d = mean + 2.0 * sigma;
  else if (mean < 6.0 * resolution)
    d = mean + sigma;
  else {
    auto middle = distances.begin() + distances.size() / 2;
    std::nth_element(distances.begin(), middle, distances.end());
    d = *middle;
  }
  return std::clamp(d, d_final, d_current);
}

double kernel_scale_for(const RegistrationOptions& o, double d_max) {
  return std::max(o.kernel_scale, o.kernel_scale_per_d_max * d_max);
}

}  // namespace

RegistrationResult register_scan(const std::vector<Eigen::Vector3f>& source_points,
                                 const RegistrationTarget& target,
                                 const Eigen::Isometry3d& T_initial,
                                 const RegistrationOptions& options) {
  validate(options);
  return register_scan(PreparedSource::prepare(source_points, options.source_voxel_size), target,
                       T_initial, options);
}

RegistrationResult register_scan(const PreparedSource& prepared, const RegistrationTarget& target,
                                 const Eigen::Isometry3d& T_initial,
                                 const RegistrationOptions& options) {
  validate(options);
  if (options.d_max_initial > target.options().search_cell_size)
    throw std::invalid_argument(
        "registration options: d_max_initial exceeds the target's search_cell_size");
  if (prepared.voxel_size() != options.source_voxel_size)
    throw std::invalid_argument("registration: the source was prepared with source_voxel_size " +
                                std::to_string(prepared.voxel_size()) + ", the options say " +
                                std::to_string(options.source_voxel_size));
  RegistrationResult result;
  result.T_target_source = T_initial;
  const std::vector<Eigen::Vector3f>& source = prepared.points();
  if (source.empty() || target.empty()) return result;
  std::vector<float> distances;
  distances.reserve(source.size());
  CorrespondenceCache cache;
  cache.reset(source.size());
  auto margin = [&](double d) { return static_cast<float>(options.search_margin * d); };

  Eigen::Isometry3d T = T_initial;
  double d_max = options.d_max_initial;
  bool converged = false;
  int iteration = 0;
  while (iteration < options.max_iterations) {
    Linearization lin = linearize(source, target, T, static_cast<float>(d_max), margin(d_max),
                                  kernel_scale_for(options, d_max), cache, distances);
    if (lin.matched < options.min_inliers) break;
    const Vector6d delta = solve_step(lin.H, lin.g);
    T = apply_left(delta, T);
    ++iteration;
    const double d_next =
        next_d_max(lin, distances, options.resolution, d_max, options.d_max_final);
    const bool schedule_settled = d_next >= d_max;
    d_max = d_next;
    if (delta.tail<3>().norm() < options.translation_epsilon &&
        delta.head<3>().norm() < options.rotation_epsilon && schedule_settled) {
      converged = true;
      break;
    }
  }

  // The solution's own matching pass.
  const double kernel = kernel_scale_for(options, d_max);
  const Linearization at = linearize(source, target, T, static_cast<float>(d_max), margin(d_max),
                                     kernel, cache, distances);
  result.T_target_source = T;
  result.iterations = iteration;
  result.d_max = d_max;
  result.inliers = at.matched;
  result.inlier_ratio = static_cast<double>(at.matched) / static_cast<double>(source.size());
  result.fitness = at.matched > 0 ? std::sqrt(at.sum_residual2 / at.matched) : 0.0;
  result.converged = converged && at.matched >= options.min_inliers;
  const double sigma = std::max(result.fitness, options.min_residual_sigma);
  result.information = at.H / (sigma * sigma);
  return result;
}

}  // namespace comap::master::registration
