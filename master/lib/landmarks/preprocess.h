#pragma once
// Per-frame pre-processing of the master's left image, computed once and shared by the
// later stages: grey levels, Sobel derivatives, the gradient magnitude, Canny edges (from
// the same derivatives) at full resolution, and the HSV image, edge mask and gradient at
// the region-growing resolution (full size / region_scale). Dark frames get an exposure
// gain (from the median grey level) that lowers the Canny thresholds and that the region
// growing applies to its colour distances.
#include <opencv2/core.hpp>

namespace comap::master::landmarks {

struct PreprocessOptions {
  double canny_low = 40.0;    // hysteresis thresholds on the L1 Sobel magnitude
  double canny_high = 120.0;  //
  int region_scale = 2;       // 1: grow regions at full size; 2: at half size
  // Exposure normalisation: gain = target_median / median grey, within [1, max_gain]; the
  // Canny thresholds are divided by it (not below canny_min_low, high >= 3 low).
  double target_median = 110.0;
  double max_gain = 3.0;
  double canny_min_low = 22.0;
  bool smooth_small = true;  // 3x3 Gaussian on the reduced image before HSV
};

struct Preprocessed {
  cv::Mat grey;                              // CV_8U, full size
  cv::Mat dx, dy;                            // CV_16S, 3x3 Sobel of grey
  cv::Mat gradient;                          // CV_32F, |dx| + |dy|
  cv::Mat edges;                             // CV_8U 0/255, Canny from dx, dy
  int scale = 1;                             // region_scale actually used
  double gain = 1.0;                         // exposure gain (>= 1 for dark frames)
  double canny_low = 0.0, canny_high = 0.0;  // thresholds used
  double noise_sigma = 0.0;  // of V at region scale, before the gain (0: not estimated)
  cv::Mat bgr_small;         // CV_8UC3 at 1/scale (area-averaged)
  cv::Mat hsv;               // CV_8UC3 at 1/scale (OpenCV HSV: H 0..179, S, V 0..255)
  cv::Mat edges_small;       // CV_8U 0/255 at 1/scale: an edge anywhere in the block
  cv::Mat gradient_small;    // CV_32F at 1/scale: the block's largest gradient
};

// `bgr` is CV_8UC3; its size must be a multiple of region_scale (640x480 is).
Preprocessed preprocess(const cv::Mat& bgr, const PreprocessOptions& options = {});

}  // namespace comap::master::landmarks
