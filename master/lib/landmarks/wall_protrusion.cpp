#include "landmarks/wall_protrusion.h"

#include <algorithm>
#include <vector>

#include "landmarks/dense_stereo.h"

namespace comap::master::landmarks {

namespace wall_protrusion {

// How far the wall lies behind the face's plane beside each vertical side (metres), for the
// sides where it is seen.
std::vector<double> wall_behind_face(const cv::Mat& disparity, const cv::Rect& b,
                                     const DisparityPlane& face_plane,
                                     const camera::StereoCamera& cam) {
  const int sw = std::max(6, b.width / 5), gap = std::max(6, b.width / 8);
  const int y = b.y + b.height / 5, h = b.height * 3 / 5;
  const cv::Rect strips[2] = {cv::Rect(b.x - gap - sw, y, sw, h),
                              cv::Rect(b.br().x + gap, y, sw, h)};
  std::vector<double> behind;
  for (const cv::Rect& strip : strips) {
    const double d = median_disparity(disparity, strip);
    if (d <= 0) continue;
    const double u = strip.x + 0.5 * strip.width, v = strip.y + 0.5 * strip.height;
    const double z_wall = cam.fx * cam.baseline / d;
    const double z_plane = cam.fx * cam.baseline / std::max(0.1, face_plane.at(u, v));
    behind.push_back(z_wall - z_plane);
  }
  return behind;
}

}  // namespace wall_protrusion

bool protrudes_from_wall(const cv::Mat& disparity, const cv::Rect& b,
                         const DisparityPlane& face_plane, const camera::StereoCamera& cam,
                         double max_protrusion) {
  const auto behind = wall_protrusion::wall_behind_face(disparity, b, face_plane, cam);
  // One side may show no wall (a window, a dark gap, a corner out of the matcher's range);
  // then the side that does decides.
  if (behind.empty()) return false;
  for (double b : behind)
    if (b <= max_protrusion) return false;
  return true;
}

bool flush_with_wall(const cv::Mat& disparity, const cv::Rect& b, const DisparityPlane& face_plane,
                     const camera::StereoCamera& cam, double min_standoff, double resolution_px) {
  // Farther away, a standoff of min_standoff is less disparity than the matcher resolves:
  // the wall beside looks flush with any face, and nothing is said.
  const cv::Point2d centre(b.x + 0.5 * b.width, b.y + 0.5 * b.height);
  const double d_face = face_plane.at(centre.x, centre.y);
  if (d_face <= 0) return false;
  const double z_face = cam.fx * cam.baseline / d_face;
  if (d_face - cam.fx * cam.baseline / (z_face + min_standoff) < resolution_px) return false;
  const auto behind = wall_protrusion::wall_behind_face(disparity, b, face_plane, cam);
  return behind.size() == 2 && behind[0] < min_standoff && behind[1] < min_standoff;
}

}  // namespace comap::master::landmarks
