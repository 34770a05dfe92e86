#include "landmarks/side_occlusion.h"

#include <algorithm>

#include "landmarks/dense_stereo.h"

namespace comap::master::landmarks {

std::array<bool, 4> occluded_sides(const cv::Mat& disparity, const cv::Rect& b,
                                   const DisparityPlane& plane, const camera::StereoCamera& cam,
                                   const Eigen::Isometry3d& T, const LandmarkExtractorOptions& o) {
  std::array<bool, 4> occluded{};
  const int t = std::max(4, std::min(b.width, b.height) / 10), gap = 3;
  const int mw = b.width * 3 / 5, mh = b.height * 3 / 5;
  const cv::Rect strips[4] = {cv::Rect(b.x - gap - t, b.y + b.height / 5, t, mh),
                              cv::Rect(b.br().x + gap, b.y + b.height / 5, t, mh),
                              cv::Rect(b.x + b.width / 5, b.y - gap - t, mw, t),
                              cv::Rect(b.x + b.width / 5, b.br().y + gap, mw, t)};
  for (int k = 0; k < 4; ++k) {
    const double d = median_disparity(disparity, strips[k]);
    if (d <= 0) continue;
    const cv::Point2d m(strips[k].x + 0.5 * strips[k].width, strips[k].y + 0.5 * strips[k].height);
    const double dp = plane.at(m.x, m.y);
    if (dp <= 0) continue;
    const double z_plane = cam.fx * cam.baseline / dp, z = cam.fx * cam.baseline / d;
    const double noise = o.dense_disparity_noise;
    if (!(z < z_plane - o.occluder_margin && d - dp > noise)) continue;
    if (k == 3) {
      const double z_far = (T * cam.point(m.x, m.y, std::max(0.1, d - noise))).z();
      const double z_near = (T * cam.point(m.x, m.y, d + noise)).z();
      if (std::min(z_far, z_near) < o.floor_tolerance &&
          std::max(z_far, z_near) > -o.floor_tolerance)
        continue;
    }
    occluded[k] = true;
  }
  return occluded;
}

}  // namespace comap::master::landmarks
