#pragma once
// One slave scan as the cores see it: the range image with the pose estimate it was taken at.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/pose.h"
#include "range/range_image.h"
#include "range/row_triangulation.h"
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
  // The slave's triangulation parameters: the master rebuilds exactly its mesh (none: the
  // slave did not mesh this scan).
  std::optional<range::TriangulationOptions> mesh_recipe;

  Eigen::Isometry3d T_world_sensor() const { return T_world_robot * T_robot_sensor; }
};

}  // namespace comap::scan
