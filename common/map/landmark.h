#pragma once
// One entry of the master's feature map (its landmark map): a door or a fire extinguisher in
// the world frame, as the master publishes it on comap/landmarks and slaves localize on it.
// Corners are top-left, top-right, bottom-right, bottom-left as seen from the front (the side
// the normal points to).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

namespace comap::map {

struct LandmarkPatch {
  std::uint32_t id = 0;
  std::string landmark_class;                          // "door" | "fire_extinguisher"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre, world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();   // unit, towards the front
  std::array<Eigen::Vector3d, 4> corners{};
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // width, height (m)
  std::array<std::uint8_t, 3> colour_rgb{};
  double visibility = 0.0;  // the best share seen, 0..1
  std::uint32_t observations = 0;
  double weight = 0.0;  // accumulated observation weight (the master's; not on the wire)
  std::int64_t first_seen_ns = 0, last_seen_ns = 0;
};

}  // namespace comap::map
