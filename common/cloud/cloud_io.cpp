#include "cloud/cloud_io.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>

namespace comap::pcl_bridge {

namespace {
std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}
}  // namespace

void write_cloud(const std::string& path, const std::vector<Eigen::Vector3f>& points) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  const std::string ext = extension(path);
  int rc = 0;
  if (ext == "ply") {
    rc = pcl::io::savePLYFileBinary(path, cloud);
  } else if (ext == "pcd") {
    rc = pcl::io::savePCDFileBinary(path, cloud);
  } else {
    throw std::invalid_argument("cannot write '" + path + "': extension must be .ply or .pcd");
  }
  if (rc != 0) throw std::runtime_error("writing point cloud '" + path + "' failed");
}

std::vector<Eigen::Vector3f> read_cloud(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const std::string ext = extension(path);
  int rc = 0;
  if (ext == "ply") {
    rc = pcl::io::loadPLYFile(path, cloud);
  } else if (ext == "pcd") {
    rc = pcl::io::loadPCDFile(path, cloud);
  } else {
    throw std::invalid_argument("cannot read '" + path + "': extension must be .ply or .pcd");
  }
  if (rc != 0) throw std::runtime_error("reading point cloud '" + path + "' failed");
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  return points;
}

}  // namespace comap::pcl_bridge
