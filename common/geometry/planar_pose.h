#pragma once
// A pose on a flat floor (x, y in metres, yaw in radians counter-clockwise from x): what a
// differential-drive robot, its planner and its drive exchange.
#include <cmath>

#include "angles.h"

namespace comap::geometry {

struct Pose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// The angle a in (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace comap::geometry
