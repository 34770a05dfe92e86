#pragma once
// A voxel map's points in a fixed order, so two maps built differently compare point by point.
#include <algorithm>
#include <vector>

#include "map/voxel_map.h"

namespace comap::testing_support {

inline std::vector<Eigen::Vector3f> sorted_points(const map::VoxelMap& map) {
  auto p = map.points();
  std::sort(p.begin(), p.end(), [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return p;
}

}  // namespace comap::testing_support
