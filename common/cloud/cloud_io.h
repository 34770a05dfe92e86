#pragma once
// Point cloud files through PCL's writers: PLY (binary) or PCD (binary) chosen by the path's
// extension. An unknown extension or a failed write throws naming the path.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace comap::pcl_bridge {

void write_cloud(const std::string& path, const std::vector<Eigen::Vector3f>& points);
std::vector<Eigen::Vector3f> read_cloud(const std::string& path);

}  // namespace comap::pcl_bridge
