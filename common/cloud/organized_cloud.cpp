#include "cloud/organized_cloud.h"

#include <cmath>
#include <limits>
#include <vector>

namespace comap::pcl_bridge {

pcl::PointCloud<pcl::PointXYZI> to_organized_cloud(const range::RangeImage& image) {
  pcl::PointCloud<pcl::PointXYZI> cloud(static_cast<std::uint32_t>(image.cols),
                                        static_cast<std::uint32_t>(image.rows));
  cloud.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const range::FanTrigonometry fan(image);
  const std::vector<float>& cos_theta = fan.cos_theta;
  const std::vector<float>& sin_theta = fan.sin_theta;
  for (int r = 0; r < image.rows; ++r) {
    const float cp = std::cos(image.row_angles[r]);
    const float sp = std::sin(image.row_angles[r]);
    for (int c = 0; c < image.cols; ++c) {
      auto& p = cloud.at(c, r);
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      const float d = image.ranges[i];
      p.intensity = image.intensities.empty() ? 0.0f : image.intensities[i];
      if (!(d > 0.0f) || !std::isfinite(d)) {
        p.x = p.y = p.z = nan;
        continue;
      }
      const float lateral = d * sin_theta[c];
      p.x = d * cos_theta[c];
      p.y = lateral * cp;
      p.z = lateral * sp;
    }
  }
  return cloud;
}

}  // namespace comap::pcl_bridge
