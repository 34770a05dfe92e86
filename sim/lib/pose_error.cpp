#include "pose_error.h"

#include <algorithm>
#include <cmath>

namespace comap::sim {

ErrorFigures error_figures(std::vector<double> v) {
  ErrorFigures f;
  if (v.empty()) return f;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  f.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  f.p95 = v[std::clamp<std::size_t>(rank, 1, n) - 1];
  f.max = v.back();
  return f;
}

PoseErrors absolute_pose_error(const std::vector<PosePair>& pairs) {
  std::vector<double> t, r;
  for (const PosePair& p : pairs) {
    t.push_back((p.estimate.translation() - p.truth.translation()).norm());
    const Eigen::Matrix3d dR = p.truth.linear().transpose() * p.estimate.linear();
    r.push_back(Eigen::AngleAxisd(dR).angle());
  }
  PoseErrors e;
  e.poses = pairs.size();
  e.translation = error_figures(std::move(t));
  e.rotation = error_figures(std::move(r));
  return e;
}

}  // namespace comap::sim
