#pragma once
// Stereo correspondence of one region of the rectified left image, in four steps:
//
// 1. Coarse disparity (coarse_disparity.h): the region's grey patch matched along the
//    epipolar line (the same rows) of the right image gives a coarse disparity and a
//    visibility score; a slanted face's two halves are matched on their own.
// 2. Outline matching (outline_matching.h): the region's left and right boundary edges
//    matched row by row (a small window across the edge, each side around its own strip's
//    disparity, sub-pixel by Gauss-Newton on the intensities, window_matching.h).
// 3. Plane fit (disparity_plane.h): a disparity plane d(u, v) = a u + b v + c fitted to the
//    edge points robustly. For rectified cameras a planar surface has exactly such a plane
//    of disparities, so every pixel of the region, its corners included, gets a depth.
// 4. Surroundings plane (surroundings_plane.h): the wall around a face flush with it,
//    textured patches fitted together with the outline, kept when both agree.
#include <opencv2/core.hpp>
#include <vector>

#include "landmarks/disparity_plane.h"

namespace comap::master::landmarks {

struct RegionStereoOptions {
  double min_disparity = 2.0;    // pixels (about 31 m at 525 px x 0.12 m)
  double max_disparity = 80.0;   // pixels (about 0.8 m)
  double min_match_score = 0.6;  // ZNCC of the region patch
  int row_step = 2;
  int half_rows = 2;                // edge window: (2 half_rows + 1) rows
  int outside_cols = 3;             // columns of the window outside the region
  int inside_cols = 7;              // columns inside
  int search = 3;                   // integer search around the coarse disparity
  double min_edge_gradient = 40.0;  // |Sobel dx| at the boundary
  double min_edge_score = 0.85;     // ZNCC of an edge window
  double min_strip_score = 0.6;     // a side's strip match standing in for its edge points
  // The surroundings (bands beside and above the region) for faces flush with a wall.
  bool surroundings = true;
  double surround_gap = 0.12;  // of the box width, skipping a door frame
  double surround_band = 0.3;  // of the box width
  int min_surround_band = 36;  // pixels: a narrow (far or oblique) face still gets its wall
  int patch_half = 5;          // 11 x 11 patches
  int patch_step = 6;          // grid spacing, pixels
  double min_patch_std = 2.5;  // grey levels of texture
  double min_patch_score = 0.8;
  double edge_weight = 0.15;  // of an outline point against a texture patch
  int min_surround_points = 12;
  double max_surround_deviation = 1.2;  // pixels between the two planes over the region
};

struct RegionStereo {
  bool ok = false;
  double coarse_disparity = 0.0;
  double match_score = 0.0;   // ZNCC of the region patch at the coarse disparity
  double right_inside = 0.0;  // share of the region's box inside the right image
  DisparityPlane plane;
  int edge_points = 0;  // inliers of the plane fit
  int sides = 0;        // boundary sides (left, right) with enough points
  double rms = 0.0;     // plane fit residual, pixels
  // The plane of the region's surroundings fitted together with its outline, when they
  // agree (a face flush with its wall); better than `plane` for such faces.
  bool surround_ok = false;
  DisparityPlane surround_plane;
  int surround_points = 0;
  std::vector<cv::Point3f> samples;  // (u, v, disparity) of every matched edge point
  int side_disparity[2] = {0, 0};    // coarse disparity of the left and right side
};

// `box` is the region's box in the left image; `mask` (CV_8U, box size) marks its pixels.
// `left_dx` is the CV_16S Sobel x-derivative of left_grey (from pre-processing).
RegionStereo match_region(const cv::Mat& left_grey, const cv::Mat& left_dx,
                          const cv::Mat& right_grey, const cv::Rect& box, const cv::Mat& mask,
                          const RegionStereoOptions& options = {});

}  // namespace comap::master::landmarks
