#include "cloud/organized_cloud.h"

#include <cmath>
#include <limits>

namespace comap::pcl_bridge {

pcl::PointCloud<pcl::PointXYZI> to_organized_cloud(const range::RangeImage& image) {
  pcl::PointCloud<pcl::PointXYZI> cloud(static_cast<std::uint32_t>(image.cols),
                                        static_cast<std::uint32_t>(image.rows));
  cloud.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      auto& p = cloud.at(c, r);
      const float d = image.range(r, c);
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      p.intensity = image.intensities.empty() ? 0.0f : image.intensities[i];
      if (!(d > 0.0f) || !std::isfinite(d)) {
        p.x = p.y = p.z = nan;
        continue;
      }
      const Eigen::Vector3f q = range::beam_point(d, image.beam_angles[c], image.row_angles[r]);
      p.x = q.x();
      p.y = q.y();
      p.z = q.z();
    }
  }
  return cloud;
}

}  // namespace comap::pcl_bridge
