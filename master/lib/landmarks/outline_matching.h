#pragma once
// Step 2 of the region stereo: the region's left and right boundary edges matched row by
// row. Every row_step-th row of the mask gives its first and last pixel (the outline). Each
// side first gets its own coarse disparity from a strip along it (a slanted face has
// different disparities at its two sides): a 21 px strip around the side's median column,
// searched 15 px around the patch's coarse disparity. Then, per row and side, the strongest
// horizontal gradient near the outline is the edge; a window across it (outside_cols
// outside, inside_cols inside, 2 half_rows + 1 rows) is matched by ZNCC within `search` px
// of the side's disparity and refined by Gauss-Newton, and the edge's own position is the
// gradient peak, sub-pixel by a parabola. A side without enough edge points (a weak
// outline) can lend its strip's disparity instead, so that an oblique face keeps its slope.
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "landmarks/disparity_plane.h"
#include "landmarks/region_stereo.h"

namespace comap::master::landmarks {

// The outline of the sampled rows: first and last mask pixel, image columns.
struct OutlineRows {
  std::vector<int> y, first, last;
  std::size_t size() const { return y.size(); }
};

// `mask` has the size of `box_in` (the region's box, possibly beyond the image); rows are
// sampled inside `box` (box_in within the image), 5 % of its height (at least the window's
// half height) in from its top and bottom.
OutlineRows outline_rows(const cv::Mat& mask, const cv::Rect& box_in, const cv::Rect& box,
                         int image_height, const RegionStereoOptions& options);

// A side's strip match.
struct SideStrip {
  int disparity = 0;  // integer: the strip's best match, else the rounded coarse disparity
  double fine = 0.0, u = 0.0, score = 0.0;  // sub-pixel disparity, column, score (0: none)
};

// The strips of the left (0) and right (1) side around the coarse disparity d0. A narrow,
// short region (an extinguisher) has one disparity and gets none: its strips would only
// see the background around it.
std::array<SideStrip, 2> match_side_strips(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                           const OutlineRows& rows, const cv::Rect& box, double d0,
                                           const RegionStereoOptions& options);

struct OutlineMatch {
  std::vector<DisparityPoint> points;  // every matched edge point
  int per_side[2] = {0, 0};            // of them on the left and right side
};

OutlineMatch match_outline(const cv::Mat& left_grey, const cv::Mat& left_dx,
                           const cv::Mat& right_grey, const OutlineRows& rows, const cv::Rect& box,
                           const std::array<SideStrip, 2>& strips,
                           const RegionStereoOptions& options);

// Edge points a side needs to count as seen.
constexpr int kMinSidePoints = 4;

// When exactly one side is seen and the other's strip matched (score >= min_strip_score),
// adds a quarter as many points (at least 4) along the missing side at the strip's
// disparity, spread over the rows' span. Returns whether it did.
bool lend_strip_disparity(const OutlineMatch& match, const OutlineRows& rows,
                          const std::array<SideStrip, 2>& strips,
                          const RegionStereoOptions& options, std::vector<DisparityPoint>& points);

}  // namespace comap::master::landmarks
