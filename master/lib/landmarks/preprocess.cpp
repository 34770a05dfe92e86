#include "landmarks/preprocess.h"

#include <algorithm>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace comap::master::landmarks {

Preprocessed preprocess(const cv::Mat& bgr, const PreprocessOptions& options) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("preprocess: the image must be CV_8UC3 BGR");
  const int s = std::max(1, options.region_scale);
  if (bgr.cols % s != 0 || bgr.rows % s != 0)
    throw std::invalid_argument("preprocess: the image size is not a multiple of region_scale");

  Preprocessed p;
  p.scale = s;
  cv::cvtColor(bgr, p.grey, cv::COLOR_BGR2GRAY);
  cv::Sobel(p.grey, p.dx, CV_16S, 1, 0, 3);
  cv::Sobel(p.grey, p.dy, CV_16S, 0, 1, 3);
  // Exposure: dark (night) frames get a gain for the colour tolerances and lower Canny
  // thresholds, so that later stages see day and night alike.
  {
    int hist[256] = {0};
    int count = 0;
    for (int y = 0; y < p.grey.rows; y += 4) {
      const std::uint8_t* row = p.grey.ptr<std::uint8_t>(y);
      for (int x = 0; x < p.grey.cols; x += 4, ++count) ++hist[row[x]];
    }
    int acc = 0, median = 0;
    while (median < 255 && (acc += hist[median]) < count / 2) ++median;
    p.gain = std::clamp(options.target_median / std::max(1, median), 1.0, options.max_gain);
  }
  p.canny_low = std::max(options.canny_min_low, options.canny_low / p.gain);
  p.canny_high = std::max(3.0 * p.canny_low, options.canny_high / p.gain);
  cv::Canny(p.dx, p.dy, p.edges, p.canny_low, p.canny_high, false);
  cv::Mat adx, ady;
  adx = cv::abs(p.dx);
  ady = cv::abs(p.dy);
  cv::Mat sum16;
  cv::add(adx, ady, sum16, cv::noArray(), CV_16S);
  sum16.convertTo(p.gradient, CV_32F);

  if (s == 1) {
    p.noise_sigma = 0.0;
    p.bgr_small = bgr;
    cv::cvtColor(bgr, p.hsv, cv::COLOR_BGR2HSV);
    p.edges_small = p.edges;
    p.gradient_small = p.gradient;
    return p;
  }
  cv::Mat& small = p.bgr_small;
  cv::resize(bgr, small, cv::Size(bgr.cols / s, bgr.rows / s), 0, 0, cv::INTER_AREA);
  if (options.smooth_small) cv::GaussianBlur(small, small, cv::Size(3, 3), 0.0);
  cv::cvtColor(small, p.hsv, cv::COLOR_BGR2HSV);
  // Noise: robust spread of horizontal differences of V over the flat parts of the image.
  {
    int hist[256] = {0};
    int count = 0;
    for (int y = 1; y < p.hsv.rows; y += 2) {
      const cv::Vec3b* row = p.hsv.ptr<cv::Vec3b>(y);
      for (int x = 1; x < p.hsv.cols; x += 2, ++count) ++hist[std::abs(row[x][2] - row[x - 1][2])];
    }
    int acc = 0, median = 0;
    while (median < 255 && (acc += hist[median]) < count / 2) ++median;
    // median |a - b| of two N(0, s) samples is 0.954 s; the +0.5 counts the integer step.
    p.noise_sigma = (median + 0.5) / 0.954;
  }
  // Block maxima: dilate with an s x s box anchored at the block origin, then subsample.
  const cv::Mat box = cv::Mat::ones(s, s, CV_8U);
  cv::Mat grown_edges, grown_gradient;
  cv::dilate(p.edges, grown_edges, box, cv::Point(0, 0));
  cv::dilate(p.gradient, grown_gradient, box, cv::Point(0, 0));
  cv::resize(grown_edges, p.edges_small, small.size(), 0, 0, cv::INTER_NEAREST);
  cv::resize(grown_gradient, p.gradient_small, small.size(), 0, 0, cv::INTER_NEAREST);
  return p;
}

}  // namespace comap::master::landmarks
