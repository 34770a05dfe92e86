#include "landmarks/false_boundary_merging.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace comap::master::landmarks {

namespace {

struct Boundary {
  float gradient_sum = 0.0f;
  int count = 0;
};

// Keyed by the two roots, the lower one in the high word.
using Boundaries = std::unordered_map<std::uint64_t, Boundary>;

// Every crossing from a pixel to its right and lower neighbour region, directly or across
// one or two edge pixels, with the strongest gradient met on the way; the gradients of the
// edge pixels go to `edge_gradients`.
Boundaries collect_boundaries(const cv::Mat& grad, const std::vector<std::uint8_t>& edge,
                              UnionFind& uf, std::vector<float>& edge_gradients) {
  const int w = grad.cols, h = grad.rows;
  Boundaries boundaries;
  boundaries.reserve(4096);
  edge_gradients.reserve(8192);
  auto visit = [&](int i, int j, float g) {
    const int a = uf.find(i), b = uf.find(j);
    if (a == b) return;
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                              static_cast<std::uint32_t>(std::max(a, b));
    Boundary& bd = boundaries[key];
    bd.gradient_sum += g;
    ++bd.count;
  };
  for (int y = 0; y < h; ++y) {
    const float* grow = grad.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      if (edge[i]) {
        edge_gradients.push_back(grow[x]);
        continue;
      }
      // Right: direct neighbour, or across one edge pixel.
      if (x + 1 < w) {
        if (!edge[i + 1]) {
          visit(i, i + 1, std::max(grow[x], grow[x + 1]));
        } else if (x + 2 < w && !edge[i + 2]) {
          visit(i, i + 2, grow[x + 1]);
        } else if (x + 3 < w && edge[i + 2] && !edge[i + 3]) {
          visit(i, i + 3, std::max(grow[x + 1], grow[x + 2]));
        }
      }
      if (y + 1 < h) {
        const float* g1 = grad.ptr<float>(y + 1);
        if (!edge[i + w]) {
          visit(i, i + w, std::max(grow[x], g1[x]));
        } else if (y + 2 < h && !edge[i + 2 * w]) {
          visit(i, i + 2 * w, g1[x]);
        } else if (y + 3 < h && edge[i + 2 * w] && !edge[i + 3 * w]) {
          visit(i, i + 3 * w, std::max(g1[x], grad.ptr<float>(y + 2)[x]));
        }
      }
    }
  }
  return boundaries;
}

struct FalseBoundary {
  int a, b;
  float mean_gradient;
  int count;
};

// The boundaries of at least three crossings below the weak limit, weakest first.
std::vector<FalseBoundary> false_boundaries(const Boundaries& boundaries, float weak) {
  std::vector<FalseBoundary> candidates;
  for (const auto& [key, bd] : boundaries) {
    const float mean = bd.gradient_sum / static_cast<float>(bd.count);
    if (mean < weak && bd.count >= 3)
      candidates.push_back(
          {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu), mean, bd.count});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const FalseBoundary& l, const FalseBoundary& r) {
              return l.mean_gradient < r.mean_gradient;
            });
  return candidates;
}

// Between two grey regions only brightness tells them apart: a boundary whose gradient
// reaches sharp_step_gradient times their brightness difference is a sharp step.
bool sharp_grey_step(const RegionColour& a, const RegionColour& b, float mean_gradient,
                     const RegionGrowingOptions& o) {
  return a.mean_s() < o.achromatic_saturation && b.mean_s() < o.achromatic_saturation &&
         mean_gradient >= o.sharp_step_gradient * std::abs(a.mean_v() - b.mean_v());
}

}  // namespace

float weak_gradient_limit(std::vector<float>& edge_gradients, const RegionGrowingOptions& options) {
  float weak = options.weak_gradient;
  if (!edge_gradients.empty()) {
    auto mid = edge_gradients.begin() + static_cast<std::ptrdiff_t>(edge_gradients.size() / 2);
    std::nth_element(edge_gradients.begin(), mid, edge_gradients.end());
    weak = std::min(weak, options.weak_fraction * *mid);
  }
  return weak;
}

bool colours_compatible(const RegionColour& a, const RegionColour& b,
                        const RegionGrowingOptions& o) {
  const double sa = a.mean_s(), sb = b.mean_s();
  const double va = std::max(1.0, a.mean_v()), vb = std::max(1.0, b.mean_v());
  const double vratio = std::max(va, vb) / std::min(va, vb);
  if (std::abs(sa - sb) > o.merge_saturation) return false;
  const bool achro_a = sa < o.achromatic_saturation, achro_b = sb < o.achromatic_saturation;
  if (achro_a && achro_b) return vratio <= o.achromatic_value_ratio;
  if (achro_a != achro_b) return false;
  double dh = std::abs(a.hue_deg() - b.hue_deg());
  if (dh > 180.0) dh = 360.0 - dh;
  return dh <= o.merge_hue_deg && vratio <= o.merge_value_ratio;
}

BoundaryMerging merge_false_boundaries(const cv::Mat& gradient,
                                       const std::vector<std::uint8_t>& edge,
                                       const RegionGrowingOptions& options, UnionFind& uf,
                                       std::vector<RegionColour>& stats) {
  BoundaryMerging out;
  std::vector<float> edge_gradients;
  const Boundaries boundaries = collect_boundaries(gradient, edge, uf, edge_gradients);
  out.weak_gradient = weak_gradient_limit(edge_gradients, options);
  for (const FalseBoundary& c : false_boundaries(boundaries, out.weak_gradient)) {
    const int a = uf.find(c.a), b = uf.find(c.b);
    if (a == b) continue;
    // Specks (tiny regions cut off by noise) merge on a weak boundary alone.
    const bool speck = std::min(stats[a].n, stats[b].n) < options.min_area / 2;
    if (!speck && !colours_compatible(stats[a], stats[b], options)) continue;
    if (!speck && sharp_grey_step(stats[a], stats[b], c.mean_gradient, options)) continue;
    const int root = uf.unite(a, b);
    RegionColour merged = stats[a];
    merged.add(stats[b]);
    stats[root] = merged;
    if (!speck) ++out.merged;
  }
  return out;
}

}  // namespace comap::master::landmarks
