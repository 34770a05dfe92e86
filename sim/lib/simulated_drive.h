#pragma once
// The simulated differential-drive base of a slave: the true pose (the simulator's only), the
// wheel odometry's drifting estimate of it, and collisions with the world.
//
// A command (v, w) held for dt moves the true pose along the exact arc, in sub-steps of at
// most max_step metres or 2 degrees; a sub-step that would put the robot's body (a disc of
// robot_radius, tested on its rim and centre at body heights between body_min_z and
// body_max_z above the floor) inside a solid is refused: the robot stops where it was and
// the drive reports blocked until a later sub-step succeeds. A round robot turning on the
// spot never collides. Robots do not collide with each other (not simulated).
//
// Odometry (the continuous form of wheel_odometry.h's model): each robot draws one wheel
// scale error s ~ N(0, translation_per_m^2) (the wheels' radius is off by s); each sub-step
// of true length ds and turn dth is measured as
//   ds_m = ds (1 + s),   dth_m = dth + e,   e ~ N(0, (k_yd deg)^2 ds / 10 m + (k_ya deg)^2 |dth| /
//   90 deg)
// (heading errors as a random walk: 1-sigma k_yd degrees per 10 m driven and k_ya per 90 deg
// turned), integrated from the true start pose (the robot's known start) at the mid-step
// heading. `drift_scale` multiplies every error (0: exact odometry).
#include <cstdint>

#include "geometry/planar_pose.h"
#include "random.h"
#include "world.h"

namespace comap::sim {

struct SimulatedDriveOptions {
  double robot_radius = 0.25;
  double body_min_z = 0.1, body_max_z = 1.0;  // metres above the floor
  double translation_per_m = 0.02;
  double yaw_deg_per_10m = 1.0;
  double yaw_deg_per_90deg = 1.0;
  double drift_scale = 1.0;
  double max_step = 0.05;  // metres

  void validate() const;
};

// True when a robot body of `radius` centred at (x, y) would be inside a solid.
bool body_collides(const World& world, double x, double y, double radius, double min_z,
                   double max_z);

class SimulatedDrive {
 public:
  SimulatedDrive(const World& world, const geometry::Pose2& start,
                 const SimulatedDriveOptions& options, std::uint64_t seed);

  // Moves for dt seconds at (v, w); returns false when a sub-step was refused (blocked).
  bool advance(double v, double w, double dt);

  const geometry::Pose2& truth() const { return truth_; }
  const geometry::Pose2& estimate() const { return estimate_; }
  bool blocked() const { return blocked_; }
  double distance() const { return distance_; }  // metres actually driven
  double scale_error() const { return scale_; }

 private:
  const World* world_;
  SimulatedDriveOptions options_;
  geometry::Pose2 truth_, estimate_;
  Rng rng_;
  double scale_ = 0.0;
  bool blocked_ = false;
  double distance_ = 0.0;
};

}  // namespace comap::sim
