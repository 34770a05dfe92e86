#pragma once
// The range image as an organized PCL cloud (width = beams, height = scan lines), the form
// PCL's organized algorithms expect. Missing returns are NaN points.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "range/range_image.h"

namespace comap::pcl_bridge {

pcl::PointCloud<pcl::PointXYZI> to_organized_cloud(const range::RangeImage& image);

}  // namespace comap::pcl_bridge
