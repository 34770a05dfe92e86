#include "landmarks/preprocess.h"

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
  cv::Canny(p.dx, p.dy, p.edges, options.canny_low, options.canny_high, false);
  cv::Mat adx, ady;
  adx = cv::abs(p.dx);
  ady = cv::abs(p.dy);
  cv::Mat sum16;
  cv::add(adx, ady, sum16, cv::noArray(), CV_16S);
  sum16.convertTo(p.gradient, CV_32F);

  if (s == 1) {
    p.bgr_small = bgr;
    cv::cvtColor(bgr, p.hsv, cv::COLOR_BGR2HSV);
    p.edges_small = p.edges;
    p.gradient_small = p.gradient;
    return p;
  }
  cv::Mat& small = p.bgr_small;
  cv::resize(bgr, small, cv::Size(bgr.cols / s, bgr.rows / s), 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, p.hsv, cv::COLOR_BGR2HSV);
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
