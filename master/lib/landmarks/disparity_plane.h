#pragma once
// The disparity plane d(u, v) = a u + b v + c of a planar surface seen by rectified cameras
// (a plane in space has exactly such a plane of disparities), and its robust fit to
// matched points: Huber IRLS, 8 iterations, Huber width 0.25 px, points beyond 6 widths
// dropped; inliers are the points within 3 widths.
#include <vector>

namespace comap::master::landmarks {

struct DisparityPlane {
  double a = 0.0, b = 0.0, c = 0.0;
  double at(double u, double v) const { return a * u + b * v + c; }
};

// A matched point (u, v) with its disparity d and a prior weight.
struct DisparityPoint {
  double u, v, d;
  double w = 1.0;
};

struct PlaneFit {
  DisparityPlane plane;
  int inliers = 0;
  double rms = 0.0;  // of the inliers, pixels
};

// Starts from the fronto-parallel plane d = d_init; a = 0 when !fit_a (points on one
// vertical line cannot tell the slope along u).
PlaneFit fit_plane(const std::vector<DisparityPoint>& points, bool fit_a, double d_init);

}  // namespace comap::master::landmarks
