#pragma once
// A scan's points as registration (registration/point_to_plane_icp.h) uses them: one centroid
// per voxel of the source voxel size (registration/voxel_hash.h: voxel_downsample), computed
// once. A scan registered to several earlier scans (the mapper's neighbours) is downsampled
// once instead of once per registration.
#include <Eigen/Core>
#include <vector>

namespace comap::master::registration {

class PreparedSource {
 public:
  PreparedSource() = default;
  // voxel_size as RegistrationOptions::source_voxel_size (0: every point). Throws
  // std::invalid_argument when it is negative or not finite.
  static PreparedSource prepare(const std::vector<Eigen::Vector3f>& points, double voxel_size);

  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  double voxel_size() const { return voxel_size_; }
  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }

 private:
  std::vector<Eigen::Vector3f> points_;
  double voxel_size_ = 0.0;
};

}  // namespace comap::master::registration
