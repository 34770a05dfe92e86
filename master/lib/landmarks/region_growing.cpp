#include "landmarks/region_growing.h"

#include <algorithm>
#include <cstdint>

#include "landmarks/colour_cone.h"
#include "landmarks/edge_assignment.h"
#include "landmarks/false_boundary_merging.h"
#include "landmarks/region_colour.h"
#include "landmarks/region_growing_level1.h"
#include "landmarks/union_find.h"

namespace comap::master::landmarks {

namespace {

// The regions of at least min_area pixels, with their full-size boxes and colours, and the
// label image of them (-1 elsewhere and for smaller regions).
void report_regions(const Preprocessed& pre, const DenseLabels& labels,
                    const std::vector<RegionColour>& stats, const RegionGrowingOptions& options,
                    Segmentation& seg) {
  const int w = pre.hsv.cols, h = pre.hsv.rows;
  const std::vector<int>& label = labels.label;
  const int nl = static_cast<int>(labels.roots.size());
  std::vector<int> area(nl, 0), x0(nl, w), y0(nl, h), x1(nl, -1), y1(nl, -1);
  std::vector<double> sx(nl, 0.0), sy(nl, 0.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int l = label[y * w + x];
      if (l < 0) continue;
      ++area[l];
      x0[l] = std::min(x0[l], x);
      x1[l] = std::max(x1[l], x);
      y0[l] = std::min(y0[l], y);
      y1[l] = std::max(y1[l], y);
      sx[l] += x;
      sy[l] += y;
    }
  }
  const int s = pre.scale;
  std::vector<int> out_index(nl, -1);
  for (int l = 0; l < nl; ++l) {
    if (area[l] < options.min_area) continue;
    const RegionColour& st = stats[labels.roots[l]];
    Region r;
    r.label = static_cast<int>(seg.regions.size());
    r.area = area[l] * s * s;
    r.box = cv::Rect(x0[l] * s, y0[l] * s, (x1[l] - x0[l] + 1) * s, (y1[l] - y0[l] + 1) * s);
    r.centroid = cv::Point2f(static_cast<float>((sx[l] / area[l] + 0.5) * s),
                             static_cast<float>((sy[l] / area[l] + 0.5) * s));
    r.mean_hsv = cv::Vec3f(static_cast<float>(st.hue_deg()), static_cast<float>(st.mean_s()),
                           static_cast<float>(std::min(255.0, st.mean_v() * pre.gain)));
    r.mean_bgr = cv::Vec3f(static_cast<float>(st.b / st.n), static_cast<float>(st.g / st.n),
                           static_cast<float>(st.r / st.n));
    r.fill =
        static_cast<float>(area[l]) / static_cast<float>((x1[l] - x0[l] + 1) * (y1[l] - y0[l] + 1));
    r.level1_parts = st.parts;
    r.touches_border = x0[l] == 0 || y0[l] == 0 || x1[l] == w - 1 || y1[l] == h - 1;
    out_index[l] = r.label;
    seg.regions.push_back(r);
  }
  seg.labels.create(h, w, CV_32S);
  for (int y = 0; y < h; ++y) {
    int* row = seg.labels.ptr<int>(y);
    for (int x = 0; x < w; ++x) {
      const int l = label[y * w + x];
      row[x] = l < 0 ? -1 : out_index[l];
    }
  }
}

}  // namespace

Segmentation grow_regions(const Preprocessed& pre, const RegionGrowingOptions& options) {
  Segmentation seg;
  seg.scale = pre.scale;
  const ConeFeatures features =
      cone_features(pre.hsv, pre.edges_small, static_cast<float>(pre.gain), options.value_weight);
  const Level1Tolerances tolerances = level1_tolerances(options, pre.gain, pre.noise_sigma);
  seg.tolerance_used = tolerances.neighbour;
  UnionFind forest = grow_level1(features, tolerances);
  std::vector<RegionColour> colours = region_colours(pre.hsv, pre.bgr_small, features.edge, forest);
  seg.level1_regions = count_regions(features.edge, forest);
  const BoundaryMerging merging =
      merge_false_boundaries(pre.gradient_small, features.edge, options, forest, colours);
  seg.weak_gradient_used = merging.weak_gradient;
  seg.false_boundaries_removed = merging.merged;
  DenseLabels labels = dense_labels(features.edge, forest);
  assign_edge_pixels(features, labels.label);
  report_regions(pre, labels, colours, options, seg);
  return seg;
}

cv::Mat region_mask(const Segmentation& seg, int region_index, const cv::Rect& roi) {
  cv::Mat mask(roi.size(), CV_8U, cv::Scalar(0));
  const int s = seg.scale;
  for (int y = 0; y < roi.height; ++y) {
    const int sy = (roi.y + y) / s;
    if (sy < 0 || sy >= seg.labels.rows) continue;
    const int* lrow = seg.labels.ptr<int>(sy);
    std::uint8_t* mrow = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      const int sx = (roi.x + x) / s;
      if (sx >= 0 && sx < seg.labels.cols && lrow[sx] == region_index) mrow[x] = 255;
    }
  }
  return mask;
}

}  // namespace comap::master::landmarks
