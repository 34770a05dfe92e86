#pragma once
// One slave scan as the cores see it: the range image with the pose estimate it was taken at.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/pose.h"
#include "range/range_image.h"
#include "time/stamp.h"

namespace comap::scan {

// A geometric feature (door, extinguisher, ...) anchored in the world frame.
struct Feature {
  std::string feature_class;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  std::array<Eigen::Vector3d, 4> corners{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                         Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // width, height
  float confidence = 0.0f;
};

struct ScanRecord {
  std::string robot_id;
  std::uint32_t seq = 0;
  Stamp stamp{};
  Eigen::Isometry3d T_world_robot = Eigen::Isometry3d::Identity();
  geometry::Matrix6d pose_covariance = geometry::Matrix6d::Identity() * 1e-4;
  Eigen::Isometry3d T_robot_sensor = Eigen::Isometry3d::Identity();
  range::RangeImage image;
  std::vector<Feature> features;

  Eigen::Isometry3d T_world_sensor() const { return T_world_robot * T_robot_sensor; }
};

}  // namespace comap::scan
