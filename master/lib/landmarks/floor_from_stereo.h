#pragma once
// Gravity and floor height from the stereo data instead of the pose the frame comes with: the
// floor plane fitted to the dense disparity of the lower image half corrects the camera's
// pitch, roll and height above the floor (yaw and the position on the floor are kept: the
// floor says nothing of them).
//
// 1. Points: every `stride`-th pixel of the lower half with a valid disparity, triangulated in
//    the left camera frame, up to max_range; only those the given pose could take for floor
//    (within max_height_error + range * tan(max_tilt_error) of its floor plane) are kept.
// 2. MSAC over point triples (deterministic): planes within the pose's uncertainty of its
//    floor, scored by truncated squared residuals in units of the inlier tolerance
//    inlier_distance + inlier_per_m * z (the depth error grows with z^2, but a floor seen at
//    grazing angle h / z turns only that share of it into its normal).
// 3. The best plane refined by least squares (the smallest eigenvector of the inliers'
//    scatter), three times with the tolerance halved each time (the foot of a wall within the
//    full tolerance would bias one fit); accepted with at least min_inliers spread over an
//    area (min_spread), not along a line.
// pose_on_floor then turns the camera so that the fitted normal is the world's up, and sets
// its height to its distance from the plane above the world floor (z = floor_z).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"

namespace comap::master::landmarks {

struct FloorFitOptions {
  int stride = 4;                  // pixels
  double max_range = 7.0;          // metres
  double max_tilt_error = 0.1;     // radians the given pose may be off in pitch and roll
  double max_height_error = 0.25;  // metres the given pose may be off in height
  double inlier_distance = 0.015;  // metres
  double inlier_per_m = 0.004;     // metres of tolerance per metre of depth
  int iterations = 80;
  int min_inliers = 200;
  // The inliers' RMS extent along their second principal axis must reach this (metres): a
  // floor is an area, not a line of wall points at the floor's height.
  double min_spread = 0.3;
};

struct FloorFit {
  bool ok = false;
  Eigen::Vector3d normal_camera = -Eigen::Vector3d::UnitY();  // up, in the left camera frame
  double camera_height = 0.0;  // the camera's distance above the plane (metres)
  int inliers = 0, points = 0;
};

// `disparity`: CV_32F, invalid < 0 (dense_stereo.h). `T_world_left`: the given pose, whose
// floor (z = floor_z) seeds and bounds the search.
FloorFit fit_floor(const cv::Mat& disparity, const camera::StereoCamera& camera,
                   const Eigen::Isometry3d& T_world_left, double floor_z,
                   const FloorFitOptions& options = {});

// The given pose with its gravity and height replaced by the fit's.
Eigen::Isometry3d pose_on_floor(const Eigen::Isometry3d& T_world_left, const FloorFit& fit,
                                double floor_z);

}  // namespace comap::master::landmarks
