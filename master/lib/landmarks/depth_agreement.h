#pragma once
// A face is where its plane says: the dense disparity inside it (the middle three fifths of
// its box both ways, away from the outline where semi-global matching smears the depth of the
// neighbouring surface in) agrees with the plane the region's own stereo fitted. A region
// whose outline stereo went wrong (a floor or ceiling patch, whose horizontal edges give
// the matcher nothing, fitted to a far plane and so measured door-sized) is refused. Where
// the dense matcher finds too little inside (a plain leaf, filtered as speckle), nothing
// is said.
#include <opencv2/core.hpp>

#include "landmarks/disparity_plane.h"

namespace comap::master::landmarks {

// True when the median dense disparity inside `box` is known and lies farther than
// max(noise_px, relative * plane) from the plane at the box's centre. `disparity` is dense,
// CV_32F (invalid: <= 0).
bool disagrees_with_dense_depth(const cv::Mat& disparity, const cv::Rect& box,
                                const DisparityPlane& plane, double noise_px, double relative);

}  // namespace comap::master::landmarks
