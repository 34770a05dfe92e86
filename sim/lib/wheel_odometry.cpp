#include "wheel_odometry.h"

#include <cmath>

#include "geometry/angles.h"
#include "random.h"

namespace comap::sim {

namespace {

using geometry::kDeg;
constexpr double kMinDrive = 1e-3;  // metres: closer stations are one turn apart

double wrap(double angle) { return std::remainder(angle, 2.0 * M_PI); }

// The odometry state and its covariance, advanced by measured motions.
class Integrator {
 public:
  Integrator(const PlanarPose& start, const WheelOdometryOptions& options, std::uint64_t seed)
      : o_(options), rng_(seed) {
    state_.pose = start;
  }

  void turn(double angle) {
    if (angle == 0.0) return;
    const double sigma = o_.yaw_deg_per_90deg * kDeg * std::abs(angle) / (M_PI / 2.0);
    state_.pose.yaw = wrap(state_.pose.yaw + angle + sigma * rng_.normal());
    state_.covariance(2, 2) += sigma * sigma;
    state_.turned += std::abs(angle);
  }

  void drive(double d) {
    const double sigma_d = o_.translation_per_m * d;
    const double sigma_h = o_.yaw_deg_per_10m * kDeg * d / 10.0;
    const double e_d = sigma_d * rng_.normal();
    const double e_h = sigma_h * rng_.normal();
    const double c = std::cos(state_.pose.yaw), s = std::sin(state_.pose.yaw);
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(0, 2) = -d * s;
    F(1, 2) = d * c;
    Eigen::Matrix<double, 3, 2> G;
    G << c, -d * s / 2.0, s, d * c / 2.0, 0.0, 1.0;
    const Eigen::Vector2d q(sigma_d * sigma_d, sigma_h * sigma_h);
    state_.covariance = F * state_.covariance * F.transpose() + G * q.asDiagonal() * G.transpose();
    const double heading = state_.pose.yaw + e_h / 2.0;
    state_.pose.x += (d + e_d) * std::cos(heading);
    state_.pose.y += (d + e_d) * std::sin(heading);
    state_.pose.yaw = wrap(state_.pose.yaw + e_h);
    state_.distance += d;
  }

  const OdometryPose& state() const { return state_; }

 private:
  WheelOdometryOptions o_;
  Rng rng_;
  OdometryPose state_;
};

}  // namespace

std::vector<OdometryPose> integrate_wheel_odometry(const std::vector<PlanarPose>& path,
                                                   const WheelOdometryOptions& options,
                                                   std::uint64_t stream_seed) {
  std::vector<OdometryPose> out;
  if (path.empty()) return out;
  Integrator odo(path.front(), options, stream_seed);
  out.push_back(odo.state());
  for (std::size_t k = 1; k < path.size(); ++k) {
    const PlanarPose& from = path[k - 1];
    const PlanarPose& to = path[k];
    const double dx = to.x - from.x, dy = to.y - from.y;
    const double d = std::hypot(dx, dy);
    if (d < kMinDrive) {
      odo.turn(wrap(to.yaw - from.yaw));
    } else {
      const double heading = std::atan2(dy, dx);
      odo.turn(wrap(heading - from.yaw));
      odo.drive(d);
      odo.turn(wrap(to.yaw - heading));
    }
    out.push_back(odo.state());
  }
  return out;
}

geometry::Matrix6d pose_covariance(const Eigen::Matrix3d& planar, const WheelOdometryOptions& o) {
  geometry::Matrix6d C = geometry::Matrix6d::Zero();
  const int index[3] = {0, 1, 5};  // x, y, yaw
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) C(index[r], index[c]) = planar(r, c);
  C.diagonal().array() += o.floor_variance;
  return (C + C.transpose()) / 2.0;  // exactly symmetric
}

}  // namespace comap::sim
