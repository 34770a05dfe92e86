#include "landmarks/region_growing.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace comap::master::landmarks {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  // Returns the surviving root.
  int unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return a;
    if (b < a) std::swap(a, b);
    parent[b] = a;
    return a;
  }
};

// Colour statistics of a set of pixels, mergeable.
struct Stats {
  double n = 0;
  double ca = 0, cb = 0;  // chroma vector sum
  double s = 0, v = 0;    // saturation, value sums
  double b = 0, g = 0, r = 0;
  int parts = 1;
  void add(const Stats& o) {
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

bool compatible(const Stats& a, const Stats& b, const RegionGrowingOptions& o) {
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

struct Boundary {
  float gradient_sum = 0.0f;
  int count = 0;
};

}  // namespace

Segmentation grow_regions(const Preprocessed& pre, const RegionGrowingOptions& options) {
  const cv::Mat& hsv = pre.hsv;
  const int w = hsv.cols, h = hsv.rows, n = w * h;
  Segmentation seg;
  seg.scale = pre.scale;

  // Cone features: chroma vector (C cos H, C sin H) and weighted V, C = S * V / 255, all
  // times the frame's exposure gain.
  const float gain = static_cast<float>(pre.gain);
  std::vector<float> fa(n), fb(n), fv(n);
  std::vector<std::uint8_t> edge(n);
  float cos_table[256], sin_table[256];  // OpenCV hue 0..179 in steps of 2 degrees
  for (int i = 0; i < 256; ++i) {
    cos_table[i] = static_cast<float>(std::cos(i * 2.0 * kPi / 180.0));
    sin_table[i] = static_cast<float>(std::sin(i * 2.0 * kPi / 180.0));
  }
  for (int y = 0; y < h; ++y) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
    const std::uint8_t* erow = pre.edges_small.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      const float c = gain * row[x][1] * row[x][2] / 255.0f;
      fa[i] = c * cos_table[row[x][0]];
      fb[i] = c * sin_table[row[x][0]];
      fv[i] = gain * options.value_weight * row[x][2];
      edge[i] = erow[x] != 0;
    }
  }
  // Tolerances never below the (amplified) noise: dark frames are noisier after the gain.
  const float noise = gain * static_cast<float>(pre.noise_sigma);
  const float tol1 = std::max(options.level1_tolerance, options.noise_factor * noise);
  const float tolm = std::max(options.mean_tolerance, options.mean_noise_factor * noise);
  seg.tolerance_used = tol1;
  const float tol2 = tol1 * tol1;
  auto close = [&](int i, int j) {
    const float da = fa[i] - fa[j], db = fb[i] - fb[j], dv = fv[i] - fv[j];
    return da * da + db * db + dv * dv < tol2;
  };

  // Level 1: seeded growth in scan order. A pixel joins when it is no edge, close to the
  // neighbour it is reached from and close to the region's running mean (so that a chain of
  // small steps, e.g. blurred boundary pixels, cannot carry a region into the next one).
  UnionFind uf(n);
  {
    const float mtol2 = tolm * tolm;
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<int> stack;
    stack.reserve(4096);
    for (int seed = 0; seed < n; ++seed) {
      if (edge[seed] || seen[seed]) continue;
      seen[seed] = 1;
      double sa = fa[seed], sb = fb[seed], sv = fv[seed];
      int count = 1;
      stack.clear();
      stack.push_back(seed);
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        const int x = p % w;
        const int nbr[4] = {x > 0 ? p - 1 : -1, x + 1 < w ? p + 1 : -1, p >= w ? p - w : -1,
                            p + w < n ? p + w : -1};
        const float ma = static_cast<float>(sa / count), mb = static_cast<float>(sb / count),
                    mv = static_cast<float>(sv / count);
        for (int q : nbr) {
          if (q < 0 || edge[q] || seen[q] || !close(p, q)) continue;
          const float da = fa[q] - ma, db = fb[q] - mb, dv = fv[q] - mv;
          if (da * da + db * db + dv * dv >= mtol2) continue;
          seen[q] = 1;
          uf.parent[q] = seed;
          sa += fa[q];
          sb += fb[q];
          sv += fv[q];
          ++count;
          stack.push_back(q);
        }
      }
    }
  }
  std::vector<Stats> stats(n);
  for (int y = 0; y < h; ++y) {
    const cv::Vec3b* hrow = hsv.ptr<cv::Vec3b>(y);
    const cv::Vec3b* brow = pre.bgr_small.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      if (edge[i]) continue;
      Stats& st = stats[uf.find(i)];
      st.n += 1;
      const float c = hrow[x][1] * hrow[x][2] / 255.0f;
      st.ca += c * cos_table[hrow[x][0]];
      st.cb += c * sin_table[hrow[x][0]];
      st.s += hrow[x][1];
      st.v += hrow[x][2];
      st.b += brow[x][0];
      st.g += brow[x][1];
      st.r += brow[x][2];
    }
  }
  for (int i = 0; i < n; ++i)
    if (!edge[i] && uf.find(i) == i) ++seg.level1_regions;

  // Level 2: boundaries between different regions, across at most two pixels (a thin
  // edge line), with the strongest gradient met on the way.
  const cv::Mat& grad = pre.gradient_small;
  std::unordered_map<std::uint64_t, Boundary> boundaries;
  boundaries.reserve(4096);
  std::vector<float> edge_gradients;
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
  float weak = options.weak_gradient;
  if (!edge_gradients.empty()) {
    auto mid = edge_gradients.begin() + static_cast<std::ptrdiff_t>(edge_gradients.size() / 2);
    std::nth_element(edge_gradients.begin(), mid, edge_gradients.end());
    weak = std::min(weak, options.weak_fraction * *mid);
  }
  seg.weak_gradient_used = weak;

  struct Candidate {
    int a, b;
    float mean_gradient;
    int count;
  };
  std::vector<Candidate> candidates;
  for (const auto& [key, bd] : boundaries) {
    const float mean = bd.gradient_sum / static_cast<float>(bd.count);
    if (mean < weak && bd.count >= 3)
      candidates.push_back(
          {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu), mean, bd.count});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& l, const Candidate& r) {
    return l.mean_gradient < r.mean_gradient;
  });
  for (const Candidate& c : candidates) {
    const int a = uf.find(c.a), b = uf.find(c.b);
    if (a == b) continue;
    // Specks (tiny regions cut off by noise) merge on a weak boundary alone.
    const bool speck = std::min(stats[a].n, stats[b].n) < options.min_area / 2;
    if (!speck && !compatible(stats[a], stats[b], options)) continue;
    // Between two grey regions only brightness tells them apart. A false boundary there is
    // where a slow change (light fall-off) was cut: its gradient is small against the
    // brightness the sides differ by. A faint but sharp outline (a grey door on grey carpet)
    // carries that whole difference as one step.
    if (!speck && stats[a].mean_s() < options.achromatic_saturation &&
        stats[b].mean_s() < options.achromatic_saturation &&
        c.mean_gradient >=
            options.sharp_step_gradient * std::abs(stats[a].mean_v() - stats[b].mean_v()))
      continue;
    const int root = uf.unite(a, b);
    Stats merged = stats[a];
    merged.add(stats[b]);
    stats[root] = merged;
    if (!speck) ++seg.false_boundaries_removed;
  }

  // Dense labels, then edge pixels join the closest-coloured labelled neighbour (2 passes).
  std::vector<int> label(n, -1);
  std::vector<int> root_index(n, -1);
  std::vector<int> roots;
  for (int i = 0; i < n; ++i) {
    if (edge[i]) continue;
    const int r = uf.find(i);
    if (root_index[r] < 0) {
      root_index[r] = static_cast<int>(roots.size());
      roots.push_back(r);
    }
    label[i] = root_index[r];
  }
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> next = label;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int i = y * w + x;
        if (label[i] >= 0) continue;
        int best = -1;
        float best_d = 0.0f;
        const int nbr[4] = {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1, y > 0 ? i - w : -1,
                            y + 1 < h ? i + w : -1};
        for (int j : nbr) {
          if (j < 0 || label[j] < 0) continue;
          const float da = fa[i] - fa[j], db = fb[i] - fb[j], dv = fv[i] - fv[j];
          const float d = da * da + db * db + dv * dv;
          if (best < 0 || d < best_d) {
            best = label[j];
            best_d = d;
          }
        }
        next[i] = best;
      }
    }
    label.swap(next);
  }

  // Final statistics per label.
  const int nl = static_cast<int>(roots.size());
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
    const Stats& st = stats[roots[l]];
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
