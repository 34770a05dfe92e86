#pragma once
// Wheel odometry that drifts: the pose a robot believes it has at each of its stations when
// it only integrates its wheels from the first one.
//
// Path. Between station k and k+1 the robot turns in place to face station k+1, drives the
// straight segment to it, and turns in place to the station's yaw (stations closer than
// 1 mm: one turn, no drive). Turns take the short way (|angle| <= 180 deg).
//
// Errors, independent per motion, drawn from the seeded stream of one robot:
//   straight segment of true length d:
//     measured length  d_m = d + e_d,       e_d  ~ N(0, (k_t d)^2)           k_t =
//     translation_per_m heading drift    e_h ~ N(0, (k_yd d / 10 m)^2)                        k_yd
//     = yaw_deg_per_10m
//   turn of true angle a:
//     measured angle   a_m = a + e_a,       e_a  ~ N(0, (k_ya |a| / 90 deg)^2)  k_ya =
//     yaw_deg_per_90deg
// The estimate integrates the measured motions from the true first station (the robot's known
// start): a turn adds a_m to the yaw; a drive from (x, y, yaw) lands at
//     x' = x + d_m cos(yaw + e_h / 2),  y' = y + d_m sin(yaw + e_h / 2),  yaw' = yaw + e_h
// (the drift spread over the segment: the midpoint heading). Defaults: 2 % of the distance,
// 1 deg per 10 m driven and 1 deg per 90 deg turned, all 1-sigma.
//
// Covariance of (x, y, yaw), propagated with the same model linearised at the estimate
// (P_0 = 0):
//   turn:  P_yaw,yaw += (k_ya |a| / 90 deg)^2
//   drive: P' = F P F^T + G diag((k_t d)^2, (k_yd d / 10 m)^2) G^T,
//          F = [1 0 -d s; 0 1 d c; 0 0 1],  G = [c -d s/2; s d c/2; 0 1],  c, s = cos, sin(yaw)
// As the 6x6 pose covariance of (x, y, z, roll, pitch, yaw) (idl/common.idl) it fills the x,
// y, yaw block; z, roll and pitch (a flat floor) and every diagonal entry get `floor_variance`
// more, so the matrix is never singular.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/pose.h"

namespace comap::sim {

struct WheelOdometryOptions {
  double translation_per_m = 0.02;  // 1-sigma length error per metre driven (fraction)
  double yaw_deg_per_10m = 1.0;     // 1-sigma heading error per 10 m driven, degrees
  double yaw_deg_per_90deg = 1.0;   // 1-sigma heading error per 90 deg turned, degrees
  double floor_variance = 1e-6;     // added to every variance (m^2, rad^2)
  std::uint64_t seed = 1;           // the stream of one robot is derive_seed(seed, its id)
};

// A pose on the floor: position in metres, yaw in radians (counter-clockwise from x).
struct PlanarPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

struct OdometryPose {
  PlanarPose pose;                                       // what the wheels say
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of (x, y, yaw)
  double distance = 0.0;                                 // metres driven since the start
  double turned = 0.0;                                   // radians turned since the start
};

// The odometry at every station of `path` (true poses in visiting order); element 0 is the
// start itself. `stream_seed` selects the robot's errors (the same seed, the same drift).
std::vector<OdometryPose> integrate_wheel_odometry(const std::vector<PlanarPose>& path,
                                                   const WheelOdometryOptions& options,
                                                   std::uint64_t stream_seed);

// The 6x6 pose covariance of (x, y, z, roll, pitch, yaw) described above.
geometry::Matrix6d pose_covariance(const Eigen::Matrix3d& planar_covariance,
                                   const WheelOdometryOptions& options);

}  // namespace comap::sim
