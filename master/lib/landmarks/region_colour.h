#pragma once
// The colour of a set of pixels as mergeable sums: the chroma vector (for the mean hue),
// saturation, value and BGR, before the exposure gain. Level 2 compares and merges these,
// the segmentation reports their means.
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "landmarks/colour_cone.h"
#include "landmarks/union_find.h"

namespace comap::master::landmarks {

struct RegionColour {
  double n = 0;
  double ca = 0, cb = 0;  // chroma vector sum
  double s = 0, v = 0;    // saturation, value sums
  double b = 0, g = 0, r = 0;
  int parts = 1;  // level-1 regions summed
  void add(const RegionColour& o) {
    n += o.n;
    ca += o.ca;
    cb += o.cb;
    s += o.s;
    v += o.v;
    b += o.b;
    g += o.g;
    r += o.r;
    parts += o.parts;
  }
  double hue_deg() const {
    double h = std::atan2(cb, ca) * 180.0 / kPi;
    return h < 0 ? h + 360.0 : h;
  }
  double mean_s() const { return s / n; }
  double mean_v() const { return v / n; }
};

// The colour of every region of `forest`, indexed by its root pixel (entries of non-roots
// stay empty). Edge pixels (`edge`, per pixel) count for no region. `hsv` (OpenCV HSV) and
// `bgr` are CV_8UC3 at region scale.
std::vector<RegionColour> region_colours(const cv::Mat& hsv, const cv::Mat& bgr,
                                         const std::vector<std::uint8_t>& edge, UnionFind& forest);

}  // namespace comap::master::landmarks
