#include "map/scan_points.h"

#include <cmath>

namespace comap::map {

ScanPoints scan_points(const range::RangeImage& image) {
  ScanPoints scan;
  scan.points = range::to_points(image, &scan.intensities);
  if (image.colours_rgb.empty() || image.colour_seen.size() != image.size() ||
      image.colours_rgb.size() != 3 * image.size())
    return scan;
  // The same returns, in the same order, as to_points.
  scan.colours_rgb.reserve(3 * scan.points.size());
  scan.colour_seen.reserve(scan.points.size());
  for (std::size_t i = 0; i < image.size(); ++i) {
    const float d = image.ranges[i];
    if (!(d > 0.0f) || !std::isfinite(d)) continue;
    scan.colours_rgb.insert(scan.colours_rgb.end(), image.colours_rgb.begin() + 3 * i,
                            image.colours_rgb.begin() + 3 * i + 3);
    scan.colour_seen.push_back(image.colour_seen[i]);
  }
  return scan;
}

}  // namespace comap::map
