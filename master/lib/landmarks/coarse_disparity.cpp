#include "landmarks/coarse_disparity.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "landmarks/window_matching.h"

namespace comap::master::landmarks {

CoarseMatch match_patch(const cv::Mat& left_grey, const cv::Mat& right_grey, cv::Rect t,
                        const RegionStereoOptions& o) {
  CoarseMatch m;
  const int dmax = static_cast<int>(std::ceil(o.max_disparity));
  const int dmin = static_cast<int>(std::floor(o.min_disparity));
  const int crop = std::clamp(dmax - t.x, 0, t.width / 2);
  t.x += crop;
  t.width -= crop;
  const int bx0 = std::max(0, t.x - dmax);
  const int bx1 = std::min(right_grey.cols, t.x + t.width - dmin);
  if (t.width < 4 || bx1 - bx0 <= t.width) return m;
  const cv::Rect band(bx0, t.y, bx1 - bx0, t.height);
  const bool half = t.width >= 40 && t.height >= 40;  // small patches keep every pixel
  cv::Mat tpl = left_grey(t), strip = right_grey(band);
  if (half) {
    cv::resize(tpl, tpl, cv::Size(t.width / 2, t.height / 2), 0, 0, cv::INTER_AREA);
    cv::resize(strip, strip, cv::Size(band.width / 2, t.height / 2), 0, 0, cv::INTER_AREA);
  }
  if (strip.cols <= tpl.cols) return m;
  cv::Mat result;
  cv::matchTemplate(strip, tpl, result, cv::TM_CCOEFF_NORMED);
  double best = -2;
  cv::Point at;
  cv::minMaxLoc(result, nullptr, &best, nullptr, &at);
  double pos = at.x;
  if (at.x > 0 && at.x + 1 < result.cols)
    pos += parabola_offset(result.at<float>(0, at.x - 1), result.at<float>(0, at.x),
                           result.at<float>(0, at.x + 1));
  const double scale = half ? 2.0 : 1.0;
  m.ok = true;
  m.disparity = t.x - (bx0 + pos * scale);
  m.score = best;
  return m;
}

CoarseMatch coarse_disparity(const cv::Mat& left_grey, const cv::Mat& right_grey,
                             const cv::Rect& box, const RegionStereoOptions& o) {
  const cv::Rect image(0, 0, left_grey.cols, left_grey.rows);
  const int margin = 4;
  const cv::Rect t =
      cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
      image;
  CoarseMatch m = match_patch(left_grey, right_grey, t, o);
  if (m.score < o.min_match_score && t.width >= 16) {
    const int hw = t.width / 2;
    const CoarseMatch a = match_patch(left_grey, right_grey, cv::Rect(t.x, t.y, hw, t.height), o);
    const CoarseMatch b =
        match_patch(left_grey, right_grey, cv::Rect(t.x + hw, t.y, t.width - hw, t.height), o);
    if (a.ok && b.ok && std::min(a.score, b.score) >= o.min_match_score)
      m = {true, 0.5 * (a.disparity + b.disparity), std::min(a.score, b.score)};
  }
  return m;
}

double right_inside(const cv::Rect& box, double d, int image_width) {
  const double x0 = box.x - d, x1 = box.x + box.width - d;
  const double inside = std::min<double>(x1, image_width) - std::max(0.0, x0);
  return std::clamp(inside / box.width, 0.0, 1.0);
}

}  // namespace comap::master::landmarks
