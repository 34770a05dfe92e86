#pragma once
// What the slave's path following needs of a differential-drive base: its pose estimate (the
// wheel odometry, in the world frame of the map), a velocity command, and whether the base
// refused the last command (a bumper, a motor fault). A real base driver and the simulator's
// drive (sim/harness) both implement it; the follower never sees which.
#include "geometry/planar_pose.h"

namespace comap::slave {

struct DriveCommand {
  double v = 0.0;  // forward speed, m/s
  double w = 0.0;  // turn rate, rad/s, counter-clockwise
};

class Drive {
 public:
  virtual ~Drive() = default;
  virtual geometry::Pose2 estimate() const = 0;
  virtual void command(const DriveCommand& command) = 0;
  virtual bool blocked() const = 0;
};

}  // namespace comap::slave
