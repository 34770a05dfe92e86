#pragma once
// Which sides of a region are hidden by a nearer surface, from the dense disparity: a strip
// just outside each side (3 px away, a tenth of the box's smaller side but at least 4 px
// thick, along the middle three fifths of the side) whose median disparity is clearly
// nearer than the region's disparity plane at the strip's centre: by occluder_margin in
// depth, and by more than dense stereo's noise in disparity (a fixed share of a pixel, so a
// large share of a far face's depth). Below the face, a surface that may be the floor
// within that noise (its world height along the ray between the disparities d -+ noise
// within floor_tolerance of z = 0) lies nearer but hides nothing of the face's bottom edge.
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"
#include "landmarks/disparity_plane.h"
#include "landmarks/landmark_extractor_options.h"

namespace comap::master::landmarks {

// Occluded (left, right, top, bottom). `disparity` is dense, CV_32F (invalid: <= 0).
std::array<bool, 4> occluded_sides(const cv::Mat& disparity, const cv::Rect& box,
                                   const DisparityPlane& plane, const camera::StereoCamera& camera,
                                   const Eigen::Isometry3d& T_world_left,
                                   const LandmarkExtractorOptions& options);

}  // namespace comap::master::landmarks
