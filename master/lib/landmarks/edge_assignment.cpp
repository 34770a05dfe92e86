#include "landmarks/edge_assignment.h"

namespace comap::master::landmarks {

DenseLabels dense_labels(const std::vector<std::uint8_t>& edge, UnionFind& forest) {
  const int n = static_cast<int>(edge.size());
  DenseLabels out;
  out.label.assign(n, -1);
  std::vector<int> root_index(n, -1);
  for (int i = 0; i < n; ++i) {
    if (edge[i]) continue;
    const int r = forest.find(i);
    if (root_index[r] < 0) {
      root_index[r] = static_cast<int>(out.roots.size());
      out.roots.push_back(r);
    }
    out.label[i] = root_index[r];
  }
  return out;
}

void assign_edge_pixels(const ConeFeatures& f, std::vector<int>& label, int passes) {
  const int w = f.width, h = f.height;
  for (int pass = 0; pass < passes; ++pass) {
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
          const float d = f.distance2(i, j);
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
}

}  // namespace comap::master::landmarks
