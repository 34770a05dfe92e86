#include "registration/registration_target.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace comap::master::registration {
namespace {

// Squared distance from `query` to the box of the neighbour voxel at offset o (-1, 0, 1) on
// each axis, given the query's fraction f in [0, 1) within its own voxel.
inline float box_distance_squared(const Eigen::Vector3f& fraction, int ox, int oy, int oz,
                                  float cell) {
  auto axis = [cell](float f, int o) {
    const float d = o < 0 ? f * cell : (o > 0 ? (1.0f - f) * cell : 0.0f);
    return d * d;
  };
  return axis(fraction.x(), ox) + axis(fraction.y(), oy) + axis(fraction.z(), oz);
}

}  // namespace

RegistrationTarget RegistrationTarget::build(const std::vector<Eigen::Vector3f>& points,
                                             const TargetOptions& options) {
  validate(options);
  RegistrationTarget target;
  target.options_ = options;

  // 1. Centroids.
  std::vector<Eigen::Vector3f> centroids;
  voxel_downsample(points, options.point_spacing, centroids);

  // 2. PCA normals from the neighbours within normal_radius (27 voxels of that size).
  VoxelHash near;
  near.build(centroids, options.normal_radius);
  const float radius2 = static_cast<float>(options.normal_radius * options.normal_radius);
  std::vector<Eigen::Vector3f> kept_points, kept_normals;
  kept_points.reserve(centroids.size());
  kept_normals.reserve(centroids.size());
  const auto& order = near.order();
  for (const Eigen::Vector3f& p : centroids) {
    const VoxelCoord c = voxel_of(p, near.inverse_cell_size());
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int count = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t v = near.find(voxel_key({c.x + dx, c.y + dy, c.z + dz}));
          if (v == VoxelHash::kNone) continue;
          for (std::uint32_t k = near.voxel_begin(v); k < near.voxel_begin(v + 1); ++k) {
            const Eigen::Vector3f& q = centroids[order[k]];
            if ((q - p).squaredNorm() > radius2) continue;
            const Eigen::Vector3d d = (q - p).cast<double>();  // relative: no cancellation
            sum += d;
            outer.noalias() += d * d.transpose();
            ++count;
          }
        }
    if (count < options.min_normal_neighbours) continue;
    const Eigen::Vector3d mean = sum / count;
    const Eigen::Matrix3d covariance = outer / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);
    const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);  // ascending
    const double total = lambda.sum();
    if (!(total > 0.0) || lambda(0) / total > options.max_surface_variation) continue;
    kept_points.push_back(p);
    kept_normals.push_back(solver.eigenvectors().col(0).normalized().cast<float>());
  }

  // 3. The fine level, points stored in its order.
  Level& fine = target.fine_;
  fine.hash.build(kept_points, options.fine_search_cell_size);
  target.points_.resize(kept_points.size());
  target.normals_.resize(kept_points.size());
  fine.index.resize(kept_points.size());
  for (std::size_t k = 0; k < kept_points.size(); ++k) {
    target.points_[k] = kept_points[fine.hash.order()[k]];
    target.normals_[k] = kept_normals[fine.hash.order()[k]];
    fine.index[k] = static_cast<std::uint32_t>(k);
  }
  // The coarse level: the first point of each coarse_point_spacing voxel.
  VoxelHash subsample;
  subsample.build(target.points_, options.coarse_point_spacing);
  std::vector<Eigen::Vector3f> coarse_points;
  std::vector<std::uint32_t> coarse_source;
  coarse_points.reserve(subsample.voxel_count());
  coarse_source.reserve(subsample.voxel_count());
  for (std::uint32_t v = 0; v < subsample.voxel_count(); ++v) {
    const std::uint32_t k = subsample.order()[subsample.voxel_begin(v)];
    coarse_points.push_back(target.points_[k]);
    coarse_source.push_back(k);
  }
  Level& coarse = target.coarse_;
  coarse.hash.build(coarse_points, options.search_cell_size);
  coarse.index.resize(coarse_points.size());
  for (std::size_t k = 0; k < coarse_points.size(); ++k)
    coarse.index[k] = coarse_source[coarse.hash.order()[k]];
  return target;
}

std::int32_t RegistrationTarget::nearest(const Eigen::Vector3f& query, float max_distance,
                                         float* distance_squared) const {
  const bool fine = max_distance <= fine_.hash.cell_size();
  return nearest_in(fine ? fine_ : coarse_, query, max_distance, distance_squared);
}

std::int32_t RegistrationTarget::nearest_in(const Level& level, const Eigen::Vector3f& query,
                                            float max_distance, float* distance_squared) const {
  const VoxelHash& hash = level.hash;
  const float cell = hash.cell_size();
  const float inv = hash.inverse_cell_size();
  const float limit = std::min(max_distance, cell);
  float best2 = limit * limit;
  std::int32_t best = -1;
  const Eigen::Vector3f scaled = query * inv;
  const Eigen::Vector3f floor = scaled.array().floor();
  const Eigen::Vector3f fraction = scaled - floor;
  const VoxelCoord c{static_cast<std::int32_t>(floor.x()), static_cast<std::int32_t>(floor.y()),
                     static_cast<std::int32_t>(floor.z())};
  auto scan_voxel = [&](std::uint32_t v) {
    const std::uint32_t e = hash.voxel_begin(v + 1);
    for (std::uint32_t k = hash.voxel_begin(v); k < e; ++k) {
      const std::uint32_t i = level.index[k];
      const float d2 = (points_[i] - query).squaredNorm();
      if (d2 < best2) {
        best2 = d2;
        best = static_cast<std::int32_t>(i);
      }
    }
  };
  if (const std::uint32_t v = hash.find(voxel_key(c)); v != VoxelHash::kNone) scan_voxel(v);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        if (box_distance_squared(fraction, dx, dy, dz, cell) >= best2) continue;
        const std::uint32_t v = hash.find(voxel_key({c.x + dx, c.y + dy, c.z + dz}));
        if (v != VoxelHash::kNone) scan_voxel(v);
      }
  if (distance_squared) *distance_squared = best2;
  return best;
}

}  // namespace comap::master::registration
