#include "registration/registration_target.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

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

  // 2. PCA normals from the neighbours within normal_radius (27 voxels of that size). The
  // 27 voxels' centroids are gathered once per voxel (in a fixed order, so each centroid's
  // sums are the same whichever voxel-mate came first), then every centroid of the voxel scans
  // that contiguous list.
  VoxelHash near;
  near.build(centroids, options.normal_radius);
  const float radius2 = static_cast<float>(options.normal_radius * options.normal_radius);
  const auto& order = near.order();
  std::vector<Eigen::Vector3f> normal_of(centroids.size());
  std::vector<std::uint8_t> has_plane(centroids.size(), 0);
  std::vector<float> gx, gy, gz, gd2;  // the gathered centroids, one array per axis
  for (std::uint32_t v = 0; v < near.voxel_count(); ++v) {
    const std::uint32_t first = near.voxel_begin(v), last = near.voxel_begin(v + 1);
    const VoxelCoord c = voxel_of(centroids[order[first]], near.inverse_cell_size());
    gx.clear();
    gy.clear();
    gz.clear();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t w = near.find(voxel_key({c.x + dx, c.y + dy, c.z + dz}));
          if (w == VoxelHash::kNone) continue;
          for (std::uint32_t k = near.voxel_begin(w); k < near.voxel_begin(w + 1); ++k) {
            const Eigen::Vector3f& q = centroids[order[k]];
            gx.push_back(q.x());
            gy.push_back(q.y());
            gz.push_back(q.z());
          }
        }
    const std::size_t n = gx.size();
    gd2.resize(n);
    for (std::uint32_t j = first; j < last; ++j) {
      const std::uint32_t i = order[j];
      const Eigen::Vector3f& p = centroids[i];
      // Sums relative to p (no cancellation): first moments and the upper triangle of the
      // second.
      const float px = p.x(), py = p.y(), pz = p.z();
      for (std::size_t k = 0; k < n; ++k) {  // vectorizes
        const float ex = gx[k] - px, ey = gy[k] - py, ez = gz[k] - pz;
        gd2[k] = ex * ex + ey * ey + ez * ez;
      }
      double sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
      int count = 0;
      for (std::size_t k = 0; k < n; ++k) {
        if (gd2[k] > radius2) continue;
        const double x = gx[k] - px, y = gy[k] - py, z = gz[k] - pz;
        sx += x;
        sy += y;
        sz += z;
        xx += x * x;
        xy += x * y;
        xz += x * z;
        yy += y * y;
        yz += y * z;
        zz += z * z;
        ++count;
      }
      if (count < options.min_normal_neighbours) continue;
      const Eigen::Vector3d mean = Eigen::Vector3d(sx, sy, sz) / count;
      Eigen::Matrix3d outer;
      outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
      const Eigen::Matrix3d covariance = outer / count - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(covariance);
      const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);  // ascending
      const double total = lambda.sum();
      if (!(total > 0.0) || lambda(0) / total > options.max_surface_variation) continue;
      normal_of[i] = solver.eigenvectors().col(0).normalized().cast<float>();
      has_plane[i] = 1;
    }
  }
  std::vector<Eigen::Vector3f> kept_points, kept_normals;  // in the centroids' order
  kept_points.reserve(centroids.size());
  kept_normals.reserve(centroids.size());
  for (std::size_t i = 0; i < centroids.size(); ++i) {
    if (!has_plane[i]) continue;
    kept_points.push_back(centroids[i]);
    kept_normals.push_back(normal_of[i]);
  }

  // 3. The fine level, points stored in its order.
  Level& fine = target.fine_;
  fine.hash.build(kept_points, options.fine_search_cell_size);
  target.points_.resize(kept_points.size());
  target.normals_.resize(kept_points.size());
  for (std::size_t k = 0; k < kept_points.size(); ++k) {
    target.points_[k] = kept_points[fine.hash.order()[k]];
    target.normals_[k] = kept_normals[fine.hash.order()[k]];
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
  coarse.points.resize(coarse_points.size());
  coarse.index.resize(coarse_points.size());
  for (std::size_t k = 0; k < coarse_points.size(); ++k) {
    coarse.points[k] = coarse_points[coarse.hash.order()[k]];
    coarse.index[k] = coarse_source[coarse.hash.order()[k]];
  }
  return target;
}

std::int32_t RegistrationTarget::nearest(const Eigen::Vector3f& query, float max_distance,
                                         float* distance_squared) const {
  const NearestPair n = level_for(max_distance) == 0
                            ? nearest_in<false>(fine_, points_, query, max_distance)
                            : nearest_in<false>(coarse_, coarse_.points, query, max_distance);
  if (distance_squared) *distance_squared = n.distance_squared;
  return n.index;
}

NearestPair RegistrationTarget::nearest_pair(const Eigen::Vector3f& query, float max_distance,
                                             float margin) const {
  const float limit = max_distance + margin;
  if (level_for(max_distance) == 0) return nearest_in<true>(fine_, points_, query, limit);
  NearestPair n = nearest_in<true>(coarse_, coarse_.points, query, limit);
  n.level = 1;
  return n;
}

template <bool kPair>
NearestPair RegistrationTarget::nearest_in(const Level& level,
                                           const std::vector<Eigen::Vector3f>& points,
                                           const Eigen::Vector3f& query, float max_distance) const {
  const VoxelHash& hash = level.hash;
  const float cell = hash.cell_size();
  const float inv = hash.inverse_cell_size();
  const float limit = std::min(max_distance, cell);
  // best2 <= other2: the nearest and (kPair) the second nearest so far; neighbours are pruned
  // against other2 (without kPair it stays equal to best2).
  float best2 = limit * limit, other2 = best2;
  std::uint32_t best = VoxelHash::kNone;
  const Eigen::Vector3f scaled = query * inv;
  const Eigen::Vector3f floor = scaled.array().floor();
  const Eigen::Vector3f fraction = scaled - floor;
  const VoxelCoord c{static_cast<std::int32_t>(floor.x()), static_cast<std::int32_t>(floor.y()),
                     static_cast<std::int32_t>(floor.z())};
  const Eigen::Vector3f* p = points.data();
  auto scan_voxel = [&](std::uint32_t v) {
    const std::uint32_t e = hash.voxel_begin(v + 1);
    for (std::uint32_t k = hash.voxel_begin(v); k < e; ++k) {
      const float d2 = (p[k] - query).squaredNorm();
      if (d2 < other2) {
        if (!kPair || d2 < best2) {
          other2 = kPair ? best2 : d2;
          best2 = d2;
          best = k;
        } else {
          other2 = d2;
        }
      }
    }
  };
  if (const std::uint32_t v = hash.find(voxel_key(c)); v != VoxelHash::kNone) scan_voxel(v);
  // Only the neighbours on the sides whose face lies within the limit can hold a closer point.
  const float reach = std::sqrt(other2);
  const int lo_x = fraction.x() * cell < reach ? -1 : 0,
            hi_x = (1.0f - fraction.x()) * cell < reach;
  const int lo_y = fraction.y() * cell < reach ? -1 : 0,
            hi_y = (1.0f - fraction.y()) * cell < reach;
  const int lo_z = fraction.z() * cell < reach ? -1 : 0,
            hi_z = (1.0f - fraction.z()) * cell < reach;
  for (int dx = lo_x; dx <= hi_x; ++dx)
    for (int dy = lo_y; dy <= hi_y; ++dy)
      for (int dz = lo_z; dz <= hi_z; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        if (box_distance_squared(fraction, dx, dy, dz, cell) >= other2) continue;
        const std::uint32_t v = hash.find(voxel_key({c.x + dx, c.y + dy, c.z + dz}));
        if (v != VoxelHash::kNone) scan_voxel(v);
      }
  NearestPair out;
  if (best != VoxelHash::kNone)
    out.index = static_cast<std::int32_t>(level.index.empty() ? best : level.index[best]);
  out.distance_squared = best2;
  out.other_squared = other2;
  return out;
}

}  // namespace comap::master::registration
