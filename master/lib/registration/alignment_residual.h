#pragma once
// How well a pose lays a scan onto a target, independent of how the pose was found: the RMS
// point-to-plane residual n . (T p - m) over the overlap, the source points whose nearest
// target point (registration/registration_target.h) lies within max_distance. For comparing
// poses (a registration against a reference) on the same data.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "registration/registration_target.h"

namespace comap::master::registration {

struct AlignmentResidual {
  double rms = 0.0;  // m, over the overlap
  int overlap = 0;   // source points with a target point within max_distance
};

AlignmentResidual alignment_residual(const std::vector<Eigen::Vector3f>& source_points,
                                     const RegistrationTarget& target,
                                     const Eigen::Isometry3d& T_target_source, float max_distance);

}  // namespace comap::master::registration
