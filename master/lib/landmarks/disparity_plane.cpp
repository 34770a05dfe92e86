#include "landmarks/disparity_plane.h"

#include <Eigen/Dense>
#include <cmath>

namespace comap::master::landmarks {

PlaneFit fit_plane(const std::vector<DisparityPoint>& pts, bool fit_a, double d_init) {
  PlaneFit f;
  std::vector<double> w(pts.size(), 1.0);
  Eigen::Vector3d p(0.0, 0.0, d_init);
  const double huber = 0.25;
  for (int it = 0; it < 8; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d j(fit_a ? pts[i].u : 0.0, pts[i].v, 1.0);
      const double wi = w[i] * pts[i].w;
      A += wi * j * j.transpose();
      rhs += wi * j * pts[i].d;
    }
    if (!fit_a) A(0, 0) = 1.0;
    p = A.ldlt().solve(rhs);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double r = std::abs(p(0) * pts[i].u + p(1) * pts[i].v + p(2) - pts[i].d);
      w[i] = r <= huber ? 1.0 : (r > 6 * huber ? 0.0 : huber / r);
    }
  }
  double ss = 0;
  for (const DisparityPoint& e : pts) {
    const double r = p(0) * e.u + p(1) * e.v + p(2) - e.d;
    if (std::abs(r) <= 3 * huber) {
      ss += r * r;
      ++f.inliers;
    }
  }
  f.plane = {p(0), p(1), p(2)};
  f.rms = f.inliers ? std::sqrt(ss / f.inliers) : 0.0;
  return f;
}

}  // namespace comap::master::landmarks
