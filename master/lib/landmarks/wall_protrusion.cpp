#include "landmarks/wall_protrusion.h"

#include <algorithm>

#include "landmarks/dense_stereo.h"

namespace comap::master::landmarks {

bool protrudes_from_wall(const cv::Mat& disparity, const cv::Rect& b,
                         const DisparityPlane& face_plane, const camera::StereoCamera& cam,
                         double max_protrusion) {
  const int sw = std::max(6, b.width / 5), gap = std::max(6, b.width / 8);
  const int y = b.y + b.height / 5, h = b.height * 3 / 5;
  const cv::Rect strips[2] = {cv::Rect(b.x - gap - sw, y, sw, h),
                              cv::Rect(b.br().x + gap, y, sw, h)};
  int sides = 0, protruding = 0;
  for (const cv::Rect& strip : strips) {
    const double d = median_disparity(disparity, strip);
    if (d <= 0) continue;
    ++sides;
    const double u = strip.x + 0.5 * strip.width, v = strip.y + 0.5 * strip.height;
    const double z_wall = cam.fx * cam.baseline / d;
    const double z_plane = cam.fx * cam.baseline / std::max(0.1, face_plane.at(u, v));
    if (z_wall - z_plane > max_protrusion) ++protruding;
  }
  return sides == 2 && protruding == 2;
}

}  // namespace comap::master::landmarks
