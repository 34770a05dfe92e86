#pragma once
// Between the two tangent conventions a pose's uncertainty is written in:
//  - the registration's (registration/registration_result.h): delta = (omega, v), rotation
//    first, applied on the left in the target frame: R <- Exp(omega) R, t <- Exp(omega) t + v;
//  - the pose graph's and the wire's (pose_graph.h, idl/common.idl): (dt, dtheta), translation
//    first, dt = t - t_hat in the target frame, dtheta = Log(R_hat^T R) in the source frame.
// To first order [dt; dtheta] = J [omega; v] with
//     J = [ -[t_hat]x  I ;  R_hat^T  0 ]
// so a covariance maps as J C J^T and an information matrix as J^-T I J^-1.
#include <Eigen/Geometry>

#include "geometry/pose.h"

namespace comap::master {

// J of the header at the pose T_hat (target <- source).
geometry::Matrix6d graph_from_registration_jacobian(const Eigen::Isometry3d& T_hat);

// An information matrix of the registration's convention in the pose graph's.
geometry::Matrix6d graph_information_from_registration(const Eigen::Isometry3d& T_hat,
                                                       const geometry::Matrix6d& information);

// A covariance of the pose graph's (and the wire's) convention in the registration's.
geometry::Matrix6d registration_covariance_from_graph(const Eigen::Isometry3d& T_hat,
                                                      const geometry::Matrix6d& covariance);

}  // namespace comap::master
