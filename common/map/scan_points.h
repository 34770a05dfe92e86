#pragma once
// One scan's returns as the voxel map fuses them (map/voxel_map.h): the points of a range
// image in the sensor frame, in scan order, with the intensity and the camera colour of each.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "range/range_image.h"

namespace comap::map {

struct ScanPoints {
  std::vector<Eigen::Vector3f> points;    // sensor frame, metres
  std::vector<std::uint8_t> intensities;  // empty or one per point
  std::vector<std::uint8_t> colours_rgb;  // empty or three per point (RGB)
  std::vector<std::uint8_t> colour_seen;  // empty (with colours_rgb) or one per point, 1 = seen
};

// The image's returns (range > 0 and finite, row-major: range::to_points), each with its
// intensity and colour when the image has them (range_image.h: colours_rgb, colour_seen).
ScanPoints scan_points(const range::RangeImage& image);

}  // namespace comap::map
