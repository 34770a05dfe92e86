#include "cloud/organized_cloud.h"

#include <cmath>
#include <limits>
#include <vector>

#include "range/beam_grid.h"

namespace comap::pcl_bridge {

pcl::PointCloud<pcl::PointXYZI> to_organized_cloud(const range::RangeImage& image) {
  pcl::PointCloud<pcl::PointXYZI> cloud(static_cast<std::uint32_t>(image.cols),
                                        static_cast<std::uint32_t>(image.rows));
  cloud.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const range::BeamGrid grid(image);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      auto& p = cloud.at(c, r);
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      const float d = image.ranges[i];
      p.intensity = image.intensities.empty() ? 0.0f : image.intensities[i];
      if (!(d > 0.0f) || !std::isfinite(d)) {
        p.x = p.y = p.z = nan;
        continue;
      }
      const Eigen::Vector3f q = grid.point(r, c, d);
      p.x = q.x();
      p.y = q.y();
      p.z = q.z();
    }
  }
  return cloud;
}

}  // namespace comap::pcl_bridge
