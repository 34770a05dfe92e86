#pragma once
// Multi-level region growing in HSV, bounded by edges. `grow_regions` runs four steps:
//
// 1. Cone features (colour_cone.h): every pixel at region scale becomes its HSV cone
//    colour (chroma vector and weighted V) times the frame's exposure gain, and an edge
//    flag from the pre-processing's edge mask.
// 2. Level 1 (region_growing_level1.h) grows regions from seeds pixel by pixel: a
//    4-neighbour joins when it is no edge pixel, its colour is close to the pixel it is
//    reached from and not far from the region's running mean; edges, colour steps and slow
//    drifts stop the growth, so level 1 over-segments rather than leaks. The tolerances
//    never go below the (amplified) image noise.
// 3. Level 2 (false_boundary_merging.h) compares the gradient image with the segmentation:
//    two adjacent regions whose shared boundary carries only a weak gradient (a reflection,
//    a light fall-off, a highlight stripe) and whose mean colours (region_colour.h) agree in
//    hue and saturation are merged; a real object boundary keeps its strong gradient and
//    survives.
// 4. Edge assignment (edge_assignment.h): edge pixels are given to the neighbouring region
//    of the closest colour so that boxes reach the true outline.
//
// Works at the pre-processing's region scale; boxes, areas and centroids are reported at
// full size, for the regions of at least min_area pixels.
#include <opencv2/core.hpp>
#include <vector>

#include "landmarks/preprocess.h"

namespace comap::master::landmarks {

struct RegionGrowingOptions {
  float level1_tolerance = 12.0f;  // neighbour colour distance (cone units, 0..255 scale)
  float value_weight = 0.5f;       // weight of V against the chroma vector in that distance
  float mean_tolerance = 20.0f;    // distance of a joining pixel to its region's mean
  float noise_factor = 3.0f;       // level-1 tolerance >= this times the noise
  float mean_noise_factor = 5.0f;  // mean tolerance >= this times the noise
  // Level 2: a shared boundary is false when its mean gradient is below weak_gradient and
  // below weak_fraction of the frame's median edge gradient (night scenes are darker).
  float weak_gradient = 110.0f;
  float weak_fraction = 0.6f;
  float merge_hue_deg = 18.0f;          // chromatic regions: hue difference
  float merge_saturation = 70.0f;       // |S difference|
  float merge_value_ratio = 2.2f;       // max(Va, Vb) / min(Va, Vb)
  float achromatic_saturation = 45.0f;  // S below which hue is meaningless
  float achromatic_value_ratio = 1.2f;
  // Two grey regions whose boundary's gradient reaches this many times their brightness
  // difference meet at a sharp step, an outline however faint (a 3x3 Sobel gives up to 4
  // for a clean step).
  float sharp_step_gradient = 2.0f;
  int min_area = 24;  // pixels at region scale; smaller regions are not reported
};

struct Region {
  int label = -1;        // value in Segmentation::labels
  int area = 0;          // full-size pixels
  cv::Rect box;          // full size
  cv::Point2f centroid;  // full size
  cv::Vec3f mean_hsv;    // H in degrees 0..360 (circular), S and V 0..255
  cv::Vec3f mean_bgr;    // 0..255
  float fill = 0.0f;     // area / box area
  int level1_parts = 1;  // level-1 regions merged into this one
  bool touches_border = false;
};

struct Segmentation {
  int scale = 1;
  cv::Mat labels;               // CV_32S at region scale: index into regions, or -1
  std::vector<Region> regions;  // regions of at least min_area
  int level1_regions = 0;
  int false_boundaries_removed = 0;  // level-2 merges
  float weak_gradient_used = 0.0f;
  float tolerance_used = 0.0f;  // level-1 neighbour tolerance after the noise floor
};

Segmentation grow_regions(const Preprocessed& pre, const RegionGrowingOptions& options = {});

// A full-size CV_8U mask (0/255) of one region, cropped to `roi` (full size).
cv::Mat region_mask(const Segmentation& seg, int region_index, const cv::Rect& roi);

}  // namespace comap::master::landmarks
