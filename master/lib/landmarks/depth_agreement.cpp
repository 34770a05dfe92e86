#include "landmarks/depth_agreement.h"

#include <algorithm>
#include <cmath>

#include "landmarks/dense_stereo.h"

namespace comap::master::landmarks {

bool disagrees_with_dense_depth(const cv::Mat& disparity, const cv::Rect& b,
                                const DisparityPlane& plane, double noise_px, double relative) {
  const cv::Rect inner(b.x + b.width / 5, b.y + b.height / 5, std::max(1, b.width * 3 / 5),
                       std::max(1, b.height * 3 / 5));
  const double d = median_disparity(disparity, inner);
  if (d <= 0) return false;
  const double dp = plane.at(inner.x + 0.5 * inner.width, inner.y + 0.5 * inner.height);
  return std::abs(d - dp) > std::max(noise_px, relative * std::abs(dp));
}

}  // namespace comap::master::landmarks
