#include "registration/alignment_residual.h"

#include <cmath>

namespace comap::master::registration {

AlignmentResidual alignment_residual(const std::vector<Eigen::Vector3f>& source_points,
                                     const RegistrationTarget& target,
                                     const Eigen::Isometry3d& T_target_source, float max_distance) {
  const Eigen::Matrix3f R = T_target_source.linear().cast<float>();
  const Eigen::Vector3f t = T_target_source.translation().cast<float>();
  double sum2 = 0.0;
  AlignmentResidual out;
  for (const Eigen::Vector3f& p : source_points) {
    const Eigen::Vector3f q = R * p + t;
    float d2;
    const std::int32_t m = target.nearest(q, max_distance, &d2);
    if (m < 0) continue;
    const double r = target.normals()[m].dot(q - target.points()[m]);
    sum2 += r * r;
    ++out.overlap;
  }
  out.rms = out.overlap > 0 ? std::sqrt(sum2 / out.overlap) : 0.0;
  return out;
}

}  // namespace comap::master::registration
