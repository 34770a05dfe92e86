#pragma once
// The target a scan registers to: surface points with unit normals in a voxel hash
// (registration/voxel_hash.h) for nearest-neighbour search.
//
// Built from any point set in the target frame (the fused map's voxel centroids, another
// scan's points in the world frame):
//  1. one centroid per voxel of `point_spacing` (evens out the density of a scan, whose
//     points crowd near the scanner);
//  2. each centroid's normal from the PCA of the centroids within `normal_radius` (the
//     eigenvector of the smallest eigenvalue of their covariance); a point with fewer than
//     `min_normal_neighbours` neighbours, or whose surface variation
//     lambda_min / (lambda_0 + lambda_1 + lambda_2) exceeds `max_surface_variation` (an edge,
//     a corner, clutter: no plane to slide on), is dropped;
//  3. the kept points bucketed in a voxel hash of `fine_search_cell_size` and stored in bucket
//     order, so the points of a voxel are contiguous (the fine level); one of them per voxel
//     of `coarse_point_spacing` bucketed in a hash of `search_cell_size` (the coarse level).
// nearest() searches the fine level when max_distance <= fine_search_cell_size (exact), else
// the coarse level (the nearest of its subset): it visits the query's voxel, then only those
// of the 26 neighbours whose box lies closer than the best distance so far. So the many fine
// iterations of the schedule touch ~10 points per query, the few coarse ones ~25. Each level
// keeps its points contiguous in its voxels' order and a hash sized for its voxels, so a
// query reads a few cache lines. nearest_pair() also keeps the second nearest (neighbours
// pruned against it instead of the nearest): a few more points per query.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "registration/registration_options.h"
#include "registration/voxel_hash.h"

namespace comap::master::registration {

// The result of RegistrationTarget::nearest_pair: the nearest target point within the search
// limit and a bound on every other one, so a caller can tell, after its query moved, whether
// the answer can have changed (registration/correspondence_cache.h).
struct NearestPair {
  std::int32_t index = -1;        // the nearest point within the limit (of the level), or -1
  float distance_squared = 0.0f;  // to it (when index >= 0)
  // No other point of the level lies closer than sqrt(other_squared) to the query: the second
  // nearest's distance, or the limit when nothing else lies within it.
  float other_squared = 0.0f;
  int level = 0;  // 0 fine, 1 coarse
};

class RegistrationTarget {
 public:
  RegistrationTarget() = default;
  // Throws std::invalid_argument for invalid options (registration_options.h).
  static RegistrationTarget build(const std::vector<Eigen::Vector3f>& points,
                                  const TargetOptions& options = {});

  // The index of the nearest target point within max_distance (<= search_cell_size; larger
  // values are clamped to it; beyond fine_search_cell_size: of the coarse subset) and its
  // squared distance, or -1.
  std::int32_t nearest(const Eigen::Vector3f& query, float max_distance,
                       float* distance_squared) const;
  // The level nearest() would search for max_distance, searched out to max_distance + margin
  // (clamped to the level's cell), with a bound on the other points (NearestPair).
  NearestPair nearest_pair(const Eigen::Vector3f& query, float max_distance, float margin) const;
  // The level a search within max_distance uses (NearestPair::level).
  int level_for(float max_distance) const { return max_distance <= fine_.hash.cell_size() ? 0 : 1; }

  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  const std::vector<Eigen::Vector3f>& normals() const { return normals_; }
  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  const TargetOptions& options() const { return options_; }

 private:
  TargetOptions options_;
  std::vector<Eigen::Vector3f> points_;   // in fine voxel-hash order
  std::vector<Eigen::Vector3f> normals_;  // unit, sign arbitrary
  struct Level {
    VoxelHash hash;
    // The level's points in its hash order (the coarse level's own copy; the fine level's are
    // points_) and their positions in points_ (empty for the fine level: the same order).
    std::vector<Eigen::Vector3f> points;
    std::vector<std::uint32_t> index;
  };
  template <bool kPair>
  NearestPair nearest_in(const Level& level, const std::vector<Eigen::Vector3f>& points,
                         const Eigen::Vector3f& query, float max_distance) const;
  Level fine_, coarse_;
};

}  // namespace comap::master::registration
