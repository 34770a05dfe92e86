#pragma once
// Dense disparity of a rectified pair with OpenCV's semi-global matcher, optionally on a
// reduced image for speed (the disparity is returned at full size, in full-size pixels).
#include <opencv2/core.hpp>

namespace comap::master::landmarks {

struct DenseStereoOptions {
  int min_disparity = 0;   // full-size pixels
  int max_disparity = 64;  // full-size pixels searched (min..max); rounded up to 16 at scale
  int block_size = 5;      // odd, at the working scale
  int scale = 2;           // 1: full size; 2: half size
  int uniqueness = 10;
  int speckle_window = 100;
  int speckle_range = 2;
  int disp12_max_diff = 1;
  bool three_way = true;  // MODE_SGBM_3WAY (faster) instead of MODE_SGBM
  // Pad both images on the left so that the leftmost columns (where the right image has no
  // match for the largest disparities) still get an estimate instead of OpenCV's invalid
  // border.
  bool pad_left = true;
};

// CV_32F disparity for the left image (full size); invalid pixels are negative.
// Inputs: CV_8UC1 or CV_8UC3 rectified images of the same size.
cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right,
                          const DenseStereoOptions& options = {});

// Median of the valid (positive) disparities in a rectangle (clipped to the image), or -1
// when fewer than max(10, a quarter of its pixels) are valid.
double median_disparity(const cv::Mat& disparity, const cv::Rect& rect);

// Share of pixels with ground truth (gt > 0) whose disparity lies within `tolerance` of
// it; pixels without a valid estimate count as wrong. `density` receives the share of
// ground-truth pixels with a valid estimate.
double share_within(const cv::Mat& disparity, const cv::Mat& ground_truth, double tolerance,
                    double* density = nullptr);

}  // namespace comap::master::landmarks
