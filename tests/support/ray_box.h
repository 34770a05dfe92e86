#pragma once
// Slab test of a ray from the origin against an axis-aligned box [lo, hi], for synthetic
// range images in tests and benchmarks.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace comap::testing_support {

// Distance along the unit ray `d` to the box: where the ray leaves it when `inside` (a room
// around the origin), else where it first enters. 0 for a miss.
inline float ray_box(const Eigen::Vector3f& d, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                     bool inside) {
  float t_near = 0.0f, t_far = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-9f) {
      if (0.0f < lo[i] || 0.0f > hi[i]) return 0.0f;
      continue;
    }
    float a = lo[i] / d[i], b = hi[i] / d[i];
    if (a > b) std::swap(a, b);
    t_near = std::max(t_near, a);
    t_far = std::min(t_far, b);
  }
  if (t_near > t_far) return 0.0f;
  return inside ? t_far : (t_near > 0.0f ? t_near : 0.0f);
}

}  // namespace comap::testing_support
