#pragma once
// Corner detectors run inside one accepted feature's region: Sojka's detector and, behind
// the same interface, OpenCV's goodFeaturesToTrack with the Shi-Tomasi or Harris measure.
//
// Sojka's model (E. Sojka, "A new and efficient algorithm for detecting the corners in
// digital images", 2002): a corner is where two straight, non-collinear brightness edges
// meet. For a candidate point Q every neighbour X_i with a gradient of at least min_grad
// is weighted by
//   w_i = g_i * exp(-|X_i - Q|^2 / 2 sigma_w^2) * P_i,
// where P_i = exp(-d_i^2 / 2 sigma_d^2) is the probability that the isoline through X_i
// (the line through X_i perpendicular to its gradient) passes through Q, d_i being the
// distance of Q from that line. The apparentness A(Q) = sum w_i says how much edge meets
// at Q; the weighted variance of the gradient directions, var_phi(Q), says how much the
// edges turn there (two edges meeting at an angle alpha give 2 sigma_phi ~ alpha). Corners
// are the local maxima of C(Q) = A(Q) * var_phi(Q) with A >= min_apparentness and
// 2 sigma_phi >= min_angle; the sub-pixel position is the point closest, in the weighted
// least-squares sense, to all isolines taken into account.
#include <opencv2/core.hpp>
#include <vector>

namespace comap::master::landmarks {

enum class CornerMethod { sojka, shi_tomasi, harris };
const char* to_string(CornerMethod method);

struct SojkaOptions {
  int mask_radius = 4;           // neighbourhood (2r+1)^2
  double sigma_w = 2.0;          // distance weight, pixels
  double sigma_d = 0.75;         // isoline distance, pixels
  double min_angle = 0.45;       // radians, the edges' change of direction
  double smoothing_sigma = 1.0;  // Gaussian before the gradient
  // Thresholds follow the region's contrast (g_ref: the 90th percentile of the gradient
  // size over its edge pixels), with absolute floors: gradients count from
  // max(min_grad, relative_grad g_ref), corners need an apparentness of
  // max(min_apparentness, relative_apparentness g_ref).
  double min_grad = 3.0;  // grey levels per pixel, after smoothing
  double relative_grad = 0.25;
  double min_apparentness = 10.0;
  double relative_apparentness = 1.2;
  bool subpixel = true;
};

struct CornerOptions {
  int max_corners = 24;
  double min_distance = 5.0;  // pixels between reported corners
  SojkaOptions sojka;
  // OpenCV detectors.
  double quality_level = 0.02;
  int block_size = 5;
  double harris_k = 0.04;
  bool opencv_subpixel = true;  // cornerSubPix after goodFeaturesToTrack
};

struct Corner {
  cv::Point2f position;  // full image pixels
  float response = 0.0f;
  float angle = 0.0f;  // Sojka: 2 sigma_phi (radians); 0 for the OpenCV methods
};

// Corners inside `roi` (full image coordinates) whose position lies on a non-zero pixel of
// `mask` (CV_8U of roi's size; empty = the whole roi). Strongest first.
std::vector<Corner> detect_corners(CornerMethod method, const cv::Mat& grey, const cv::Rect& roi,
                                   const cv::Mat& mask, const CornerOptions& options = {});

// Sojka's measures at one point with the absolute thresholds (exposed for tests):
// apparentness, 2 sigma_phi.
struct SojkaMeasure {
  double apparentness = 0.0;
  double angle = 0.0;
  double response = 0.0;
};
SojkaMeasure sojka_measure(const cv::Mat& gx, const cv::Mat& gy, cv::Point2f q,
                           const SojkaOptions& options);

}  // namespace comap::master::landmarks
