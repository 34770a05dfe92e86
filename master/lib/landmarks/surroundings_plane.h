#pragma once
// Step 4 of the region stereo: the plane of the region's surroundings. A face set flush in
// a wall (a door) shares the wall's plane, and the wall's smooth texture is free of the
// half-pixel quantization that vertical outline edges carry in both images. Textured
// patches (patch_half, on a patch_step grid, grey-level spread >= min_patch_std) in three
// bands, beside the region on either side and above it (past a gap that skips a door
// frame), are matched within 2 px of the outline's plane and refined; the outline's points
// stay in a joint fit with the small weight edge_weight. The joint plane is taken only when
// it agrees with the outline's within max_surround_deviation over the region: at its centre
// and both vertical sides, or, when one side only was seen (the outline's plane then has no
// slope along u), at a quarter and three quarters of the height of the seen side.
#include <opencv2/core.hpp>
#include <vector>

#include "landmarks/disparity_plane.h"
#include "landmarks/region_stereo.h"

namespace comap::master::landmarks {

// The matched texture patches (centres, refined disparities) of the bands around `box`,
// searched around `plane`.
std::vector<DisparityPoint> surroundings_points(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                                const cv::Rect& box, const DisparityPlane& plane,
                                                const RegionStereoOptions& options);

struct SurroundingsPlane {
  bool ok = false;
  DisparityPlane plane;
  int points = 0;  // texture patches matched
};

// `outline` are the outline's points, `outline_plane` their fit (fitted along u when
// `both_sides`, else seen on the left side when `left_seen`), its value at the box centre
// `d_centre`.
SurroundingsPlane surroundings_plane(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                     const cv::Rect& box,
                                     const std::vector<DisparityPoint>& outline,
                                     const DisparityPlane& outline_plane, double d_centre,
                                     bool both_sides, bool left_seen,
                                     const RegionStereoOptions& options);

}  // namespace comap::master::landmarks
