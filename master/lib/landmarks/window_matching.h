#pragma once
// Matching one window of the rectified left image along the same rows of the right image:
// zero-mean normalised cross-correlation (ZNCC) at integer disparities, and Gauss-Newton on
// the intensities for the sub-pixel disparity. The building blocks of the region stereo.
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace comap::master::landmarks {

// Sub-pixel offset of a parabola's peak through three samples at -1, 0 and 1, in
// [-0.5, 0.5].
inline double parabola_offset(double l, double c, double r) {
  const double den = l - 2.0 * c + r;
  if (std::abs(den) < 1e-12) return 0.0;
  return std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
}

// ZNCC of the left window (rows y0..y1, columns x0..x1 inclusive, CV_8U) against the right
// one shifted by -d; 0 when either window is flat.
double zncc(const cv::Mat& left, const cv::Mat& right, int y0, int y1, int x0, int x1, int d);

struct DisparityMatch {
  int disparity = -1;  // -1: no disparity of the range could be tried
  double score = -2.0;
};

// The integer disparity in [d_lo, d_hi] of the best ZNCC, leaving out those below 1 and
// those whose shifted window (with two columns for the sub-pixel step) leaves the right
// image.
DisparityMatch best_disparity(const cv::Mat& left, const cv::Mat& right, int y0, int y1, int x0,
                              int x1, int d_lo, int d_hi);

// Gauss-Newton on the disparity of one window from `d`, comparing the windows minus their
// means (bias-compensated), at most 5 steps of at most half a pixel. Returns `d` unchanged
// when it drifts more than 1.5 px from it.
double refine_disparity(const cv::Mat& left, const cv::Mat& right, int y0, int y1, int x0, int x1,
                        double d);

}  // namespace comap::master::landmarks
