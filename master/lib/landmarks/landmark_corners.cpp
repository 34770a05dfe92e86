#include "landmarks/landmark_corners.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "landmarks/mask_quad.h"

namespace comap::master::landmarks {

namespace {

cv::Mat dilated_mask(const cv::Mat& mask, int px) {
  cv::Mat out;
  cv::dilate(mask, out,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * px + 1, 2 * px + 1)));
  return out;
}

}  // namespace

std::array<cv::Point2f, 4> landmark_corners(const cv::Mat& grey, const DetectedLandmark& lm,
                                            CornerMethod method, const LandmarkExtractorOptions& o,
                                            std::array<bool, 4>* detected) {
  std::array<cv::Point2f, 4> quad = mask_quad(lm.mask, lm.mask_roi.tl());
  std::array<bool, 4> found{};
  const cv::Mat search = dilated_mask(lm.mask, 3);
  const auto corners = detect_corners(method, grey, lm.mask_roi, search, o.corners);
  const double gate = std::max(
      o.corner_gate_px, o.corner_gate_fraction * std::min(lm.box_left.width, lm.box_left.height));
  const cv::Rect inner(2, 2, grey.cols - 4, grey.rows - 4);
  for (int i = 0; i < 4; ++i) {
    if (!inner.contains(cv::Point(static_cast<int>(quad[i].x), static_cast<int>(quad[i].y))))
      continue;  // a corner on the image border is the border, not the landmark's
    double best = gate;
    for (const Corner& c : corners) {
      const double d = cv::norm(c.position - quad[i]);
      if (d < best) {
        best = d;
        quad[i] = c.position;
        found[i] = true;
      }
    }
  }
  if (detected) *detected = found;
  return quad;
}

}  // namespace comap::master::landmarks
