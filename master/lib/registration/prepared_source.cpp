#include "registration/prepared_source.h"

#include <cmath>
#include <stdexcept>

#include "registration/voxel_hash.h"

namespace comap::master::registration {

PreparedSource PreparedSource::prepare(const std::vector<Eigen::Vector3f>& points,
                                       double voxel_size) {
  if (!(std::isfinite(voxel_size) && voxel_size >= 0.0))
    throw std::invalid_argument("prepared source: voxel_size must be a finite length >= 0");
  PreparedSource out;
  out.voxel_size_ = voxel_size;
  voxel_downsample(points, voxel_size, out.points_);
  return out;
}

}  // namespace comap::master::registration
