#pragma once
// Options of the pose graph over all scans (pose_graph.h).
#include <cmath>

namespace comap::master {

struct PoseGraphOptions {
  // Odometry between two scans of one robot, when the slave's covariances do not say how much
  // uncertainty the motion added (a constant covariance, or a fix in between): 1-sigma
  // translation per metre driven and yaw per metre driven and per radian turned, the
  // magnitudes of wheel odometry (2 % of distance; 1 degree per 10 m and per 90 degrees).
  double odometry_translation_per_m = 0.02;
  double odometry_yaw_per_m = (M_PI / 180.0) / 10.0;
  double odometry_yaw_per_rad = (M_PI / 180.0) / (M_PI / 2.0);
  // Floors of every 1-sigma the graph uses, so no factor is infinitely stiff.
  double min_translation_sigma = 0.002;  // m
  double min_rotation_sigma = 0.0005;    // rad
  // A slave's estimate counts as a fix (localized, not only integrated) when its covariance's
  // trace is at most this fraction of the previous scan's: the scan is then anchored too.
  // Integrated odometry only grows its covariance; one that did not grow (1.0) is a
  // measurement of the absolute pose, as good as the robot's first.
  double fix_trace_ratio = 1.0;
  // Registration factors are robust: Cauchy loss of this scale in sigmas of the whitened
  // residual (weight 1 / (1 + r^2 / scale^2)): a registration 3 sigma off its prediction keeps
  // half its weight, a false match hundreds of sigmas off none, so it cannot drag the graph.
  double registration_loss_scale = 3.0;
  int max_iterations = 50;
  double function_tolerance = 1e-9;

  // Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

}  // namespace comap::master
