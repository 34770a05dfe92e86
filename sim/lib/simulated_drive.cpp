#include "simulated_drive.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace comap::sim {

void SimulatedDriveOptions::validate() const {
  const auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("simulated drive: ") + what);
  };
  if (!(robot_radius > 0.0)) fail("robot_radius must be > 0");
  if (!(body_max_z > body_min_z) || !(body_min_z > 0.0)) fail("need 0 < body_min_z < body_max_z");
  if (!(translation_per_m >= 0.0) || !(yaw_deg_per_10m >= 0.0) || !(yaw_deg_per_90deg >= 0.0))
    fail("odometry errors must be >= 0");
  if (!(drift_scale >= 0.0)) fail("drift_scale must be >= 0");
  if (!(max_step > 0.0)) fail("max_step must be > 0");
}

bool body_collides(const World& world, double x, double y, double radius, double min_z,
                   double max_z) {
  const double floor = world.spec().floor.height;
  constexpr int kRim = 16;
  for (const double z : {min_z, 0.5 * (min_z + max_z), max_z}) {
    if (world.inside_solid({x, y, floor + z})) return true;
    for (int k = 0; k < kRim; ++k) {
      const double a = 2.0 * geometry::kPi * k / kRim;
      if (world.inside_solid({x + radius * std::cos(a), y + radius * std::sin(a), floor + z}))
        return true;
    }
  }
  const auto& lo = world.spec().footprint_min;
  const auto& hi = world.spec().footprint_max;
  return x - radius < lo.x() || y - radius < lo.y() || x + radius > hi.x() || y + radius > hi.y();
}

SimulatedDrive::SimulatedDrive(const World& world, const geometry::Pose2& start,
                               const SimulatedDriveOptions& options, std::uint64_t seed)
    : world_(&world), options_(options), truth_(start), estimate_(start), rng_(seed) {
  options_.validate();
  scale_ = options_.drift_scale * options_.translation_per_m * rng_.normal();
}

bool SimulatedDrive::advance(double v, double w, double dt) {
  if (!(dt > 0.0)) return true;
  const double length = std::abs(v) * dt, turn = std::abs(w) * dt;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(
                                    length / options_.max_step, turn / (2.0 * geometry::kDeg)))));
  const double h = dt / steps;
  const double k_d = options_.drift_scale * options_.yaw_deg_per_10m * geometry::kDeg;
  const double k_a = options_.drift_scale * options_.yaw_deg_per_90deg * geometry::kDeg;
  for (int i = 0; i < steps; ++i) {
    const double ds = v * h, dth = w * h;
    geometry::Pose2 next = truth_;
    const double mid = truth_.yaw + 0.5 * dth;
    next.x += ds * std::cos(mid);
    next.y += ds * std::sin(mid);
    next.yaw = geometry::wrap_angle(truth_.yaw + dth);
    if (std::abs(ds) > 0.0 && body_collides(*world_, next.x, next.y, options_.robot_radius,
                                            options_.body_min_z, options_.body_max_z)) {
      blocked_ = true;
      return false;
    }
    blocked_ = false;
    truth_ = next;
    distance_ += std::abs(ds);
    // What the wheels measure.
    const double var =
        k_d * k_d * std::abs(ds) / 10.0 + k_a * k_a * std::abs(dth) / (geometry::kPi / 2);
    const double ds_m = ds * (1.0 + scale_);
    const double dth_m = dth + (var > 0.0 ? std::sqrt(var) * rng_.normal() : 0.0);
    const double mid_m = estimate_.yaw + 0.5 * dth_m;
    estimate_.x += ds_m * std::cos(mid_m);
    estimate_.y += ds_m * std::sin(mid_m);
    estimate_.yaw = geometry::wrap_angle(estimate_.yaw + dth_m);
  }
  return true;
}

}  // namespace comap::sim
