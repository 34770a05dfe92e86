#include "pose_graph/tangent_convention.h"

#include <Eigen/LU>

namespace comap::master {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& t) {
  Eigen::Matrix3d s;
  s << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return s;
}

}  // namespace

geometry::Matrix6d graph_from_registration_jacobian(const Eigen::Isometry3d& T_hat) {
  geometry::Matrix6d J = geometry::Matrix6d::Zero();
  J.topLeftCorner<3, 3>() = -skew(T_hat.translation());
  J.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity();
  J.bottomLeftCorner<3, 3>() = T_hat.rotation().transpose();
  return J;
}

geometry::Matrix6d graph_information_from_registration(const Eigen::Isometry3d& T_hat,
                                                       const geometry::Matrix6d& information) {
  const geometry::Matrix6d J_inverse = graph_from_registration_jacobian(T_hat).inverse();
  const geometry::Matrix6d I = J_inverse.transpose() * information * J_inverse;
  return 0.5 * (I + I.transpose());
}

geometry::Matrix6d registration_covariance_from_graph(const Eigen::Isometry3d& T_hat,
                                                      const geometry::Matrix6d& covariance) {
  const geometry::Matrix6d J_inverse = graph_from_registration_jacobian(T_hat).inverse();
  const geometry::Matrix6d C = J_inverse * covariance * J_inverse.transpose();
  return 0.5 * (C + C.transpose());
}

}  // namespace comap::master
