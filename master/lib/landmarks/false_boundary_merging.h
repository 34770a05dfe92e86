#pragma once
// Level 2 of the region growing: the segmentation against the gradient image. Every pair
// of level-1 regions that meet, directly or across an edge line at most two pixels thick,
// has a boundary whose mean gradient is the mean, over its crossings, of the strongest
// gradient met on the way. A boundary is false (a reflection, a light fall-off, a highlight
// stripe cut level 1) when that mean is below the weak-gradient limit: weak_gradient, and
// at most weak_fraction of the frame's median edge-pixel gradient (night scenes are
// darker). False boundaries are removed weakest first, merging their two regions when
//  - one of them is a speck (below half the minimum area: noise cut it off), or
//  - their colours agree (hue and saturation; grey regions by value alone), and, between
//    two grey regions, the boundary's gradient stays below sharp_step_gradient times their
//    brightness difference: a faint outline that carries the whole difference as one sharp
//    step (a grey door on grey carpet) is an outline, a slow change is not.
// A real object boundary keeps its strong gradient and survives.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "landmarks/region_colour.h"
#include "landmarks/region_growing.h"
#include "landmarks/union_find.h"

namespace comap::master::landmarks {

struct BoundaryMerging {
  float weak_gradient = 0.0f;  // the limit used
  int merged = 0;              // false boundaries removed (specks not counted)
};

// The limit below which a boundary's mean gradient is weak, from the gradients of the
// frame's edge pixels (reordered).
float weak_gradient_limit(std::vector<float>& edge_gradients, const RegionGrowingOptions& options);

// May two non-speck regions of these colours be one surface?
bool colours_compatible(const RegionColour& a, const RegionColour& b,
                        const RegionGrowingOptions& options);

// Merges the regions of `forest` across false boundaries; `colours` (per root) follow the
// merges. `gradient` is CV_32F at region scale, `edge` per pixel of it.
BoundaryMerging merge_false_boundaries(const cv::Mat& gradient,
                                       const std::vector<std::uint8_t>& edge,
                                       const RegionGrowingOptions& options, UnionFind& forest,
                                       std::vector<RegionColour>& colours);

}  // namespace comap::master::landmarks
