#pragma once
// Per-frame pre-processing of the master's left image, computed once and shared by the
// later stages: grey levels, Sobel derivatives, the gradient magnitude, Canny edges (from
// the same derivatives) at full resolution, and the HSV image, edge mask and gradient at
// the region-growing resolution (full size / region_scale).
#include <opencv2/core.hpp>

namespace comap::master::landmarks {

struct PreprocessOptions {
  double canny_low = 40.0;    // hysteresis thresholds on the L1 Sobel magnitude
  double canny_high = 120.0;  //
  int region_scale = 2;       // 1: grow regions at full size; 2: at half size
};

struct Preprocessed {
  cv::Mat grey;            // CV_8U, full size
  cv::Mat dx, dy;          // CV_16S, 3x3 Sobel of grey
  cv::Mat gradient;        // CV_32F, |dx| + |dy|
  cv::Mat edges;           // CV_8U 0/255, Canny from dx, dy
  int scale = 1;           // region_scale actually used
  cv::Mat bgr_small;       // CV_8UC3 at 1/scale (area-averaged)
  cv::Mat hsv;             // CV_8UC3 at 1/scale (OpenCV HSV: H 0..179, S, V 0..255)
  cv::Mat edges_small;     // CV_8U 0/255 at 1/scale: an edge anywhere in the block
  cv::Mat gradient_small;  // CV_32F at 1/scale: the block's largest gradient
};

// `bgr` is CV_8UC3; its size must be a multiple of region_scale (640x480 is).
Preprocessed preprocess(const cv::Mat& bgr, const PreprocessOptions& options = {});

}  // namespace comap::master::landmarks
