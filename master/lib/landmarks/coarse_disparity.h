#pragma once
// Step 1 of the region stereo: the coarse disparity of a region, its grey patch (the box
// and a 4 px margin) matched along the epipolar band of the right image by normalised
// cross-correlation (at half size when the patch is big), sub-pixel by a parabola. A
// slanted face spreads its disparities over the patch: when the whole patch matches poorly
// its two halves are matched on their own and must both match; the coarse disparity is then
// their mean, the score the poorer one.
#include <opencv2/core.hpp>

#include "landmarks/region_stereo.h"

namespace comap::master::landmarks {

struct CoarseMatch {
  bool ok = false;  // a band could be searched
  double disparity = 0.0, score = -2.0;
};

// One patch `t` of the left image. Near the left border a face's twin may lie partly
// outside the right image: the patch's leftmost columns (up to half of it) are left out so
// that disparities up to max_disparity can still be searched.
CoarseMatch match_patch(const cv::Mat& left_grey, const cv::Mat& right_grey, cv::Rect t,
                        const RegionStereoOptions& options);

// The region in `box` (inside the image).
CoarseMatch coarse_disparity(const cv::Mat& left_grey, const cv::Mat& right_grey,
                             const cv::Rect& box, const RegionStereoOptions& options);

// The share of `box` that lies inside the right image at disparity d.
double right_inside(const cv::Rect& box, double d, int image_width);

}  // namespace comap::master::landmarks
