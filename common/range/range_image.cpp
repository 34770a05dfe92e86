#include "range/range_image.h"

#include <cmath>

#include "range/beam_grid.h"

namespace comap::range {

bool RangeImage::is_consistent() const {
  if (rows <= 0 || cols <= 0) return false;
  const auto n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  return beam_angles.size() == static_cast<std::size_t>(cols) &&
         row_angles.size() == static_cast<std::size_t>(rows) && ranges.size() == n &&
         (intensities.empty() || intensities.size() == n) &&
         ((colours_rgb.empty() && colour_seen.empty()) ||
          (colours_rgb.size() == 3 * n && colour_seen.size() == n));
}

RangeImage RosiModel::empty_image() const {
  RangeImage image;
  image.rows = rows;
  image.cols = beams;
  const double fan = fan_degrees * M_PI / 180.0;
  const double step = fan / beams;
  image.beam_angles.resize(beams);
  // Beam centres span the fan symmetrically around the optical axis.
  for (int c = 0; c < beams; ++c)
    image.beam_angles[c] = static_cast<float>(-fan / 2 + (c + 0.5) * step);
  const double turn = rotation_degrees * M_PI / 180.0;
  image.row_angles.resize(rows);
  for (int r = 0; r < rows; ++r) image.row_angles[r] = static_cast<float>(r * turn / rows);
  image.ranges.assign(static_cast<std::size_t>(rows) * beams, 0.0f);
  return image;
}

std::vector<Eigen::Vector3f> to_points(const RangeImage& image,
                                       std::vector<std::uint8_t>* intensities_out) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(image.size());
  const bool with_intensity = intensities_out && !image.intensities.empty();
  if (intensities_out) {
    intensities_out->clear();
    if (with_intensity) intensities_out->reserve(image.size());
  }
  const BeamGrid grid(image);
  for (int r = 0; r < image.rows; ++r) {
    const float* row = image.ranges.data() + static_cast<std::size_t>(r) * image.cols;
    for (int c = 0; c < image.cols; ++c) {
      const float d = row[c];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      points.push_back(grid.point(r, c, d));
      if (with_intensity)
        intensities_out->push_back(image.intensities[static_cast<std::size_t>(r) * image.cols + c]);
    }
  }
  return points;
}

}  // namespace comap::range
