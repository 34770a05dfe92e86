#pragma once
// First and second moments of a point set, accumulated one point at a time as scalars (they
// stay in registers), for the least-squares planes of the region growing and measurement.
#include <Eigen/Core>

namespace comap::slave {

struct PointMoments {
  double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;

  void add(const Eigen::Vector3f& p) {
    const double px = p.x(), py = p.y(), pz = p.z();
    n += 1;
    x += px;
    y += py;
    z += pz;
    xx += px * px;
    xy += px * py;
    xz += px * pz;
    yy += py * py;
    yz += py * pz;
    zz += pz * pz;
  }
  Eigen::Vector3d mean() const { return Eigen::Vector3d(x, y, z) / n; }
  // E[p p^T] - mean mean^T: accumulate points about a nearby centre to avoid cancellation.
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d m = mean();
    Eigen::Matrix3d c;
    c << xx / n - m.x() * m.x(), xy / n - m.x() * m.y(), xz / n - m.x() * m.z(),  //
        0, yy / n - m.y() * m.y(), yz / n - m.y() * m.z(),                        //
        0, 0, zz / n - m.z() * m.z();
    c(1, 0) = c(0, 1);
    c(2, 0) = c(0, 2);
    c(2, 1) = c(1, 2);
    return c;
  }
};

}  // namespace comap::slave
