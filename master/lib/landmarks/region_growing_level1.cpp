#include "landmarks/region_growing_level1.h"

#include <algorithm>

namespace comap::master::landmarks {

Level1Tolerances level1_tolerances(const RegionGrowingOptions& options, double gain,
                                   double noise_sigma) {
  const float noise = static_cast<float>(gain) * static_cast<float>(noise_sigma);
  Level1Tolerances t;
  t.neighbour = std::max(options.level1_tolerance, options.noise_factor * noise);
  t.mean = std::max(options.mean_tolerance, options.mean_noise_factor * noise);
  return t;
}

UnionFind grow_level1(const ConeFeatures& f, const Level1Tolerances& tolerances) {
  const int w = f.width, n = f.size();
  const float* fa = f.a.data();
  const float* fb = f.b.data();
  const float* fv = f.v.data();
  const std::uint8_t* edge = f.edge.data();
  const float tol2 = tolerances.neighbour * tolerances.neighbour;
  const float mtol2 = tolerances.mean * tolerances.mean;
  UnionFind uf(n);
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
        if (q < 0 || edge[q] || seen[q]) continue;
        const float na = fa[p] - fa[q], nb = fb[p] - fb[q], nv = fv[p] - fv[q];
        if (!(na * na + nb * nb + nv * nv < tol2)) continue;  // ConeFeatures::distance2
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
  return uf;
}

int count_regions(const std::vector<std::uint8_t>& edge, UnionFind& forest) {
  int regions = 0;
  for (int i = 0; i < static_cast<int>(edge.size()); ++i)
    if (!edge[i] && forest.find(i) == i) ++regions;
  return regions;
}

}  // namespace comap::master::landmarks
