#pragma once
// Following a task's waypoints with a differential-drive robot within speed and turn limits,
// on the pose estimate alone.
//
// Each step aims at the current waypoint (a waypoint within waypoint_tolerance is passed;
// the last one within goal_tolerance is reached). Heading error e to the aim point:
//   |e| > turn_in_place_above: turn on the spot, w = sign(e) max_turn_rate, v = 0;
//   else: w = clamp(heading_gain e, +-max_turn_rate),
//         v = max_speed cos(e) (slower when off course, and min(.., distance / approach_time)
//             so the robot does not overshoot the last waypoint).
// At the last waypoint it turns on the spot to the target yaw (within yaw_tolerance), then
// reports `arrived`. It reports `failed` when the drive is blocked, or when it has not come
// stall_distance closer to its waypoint within stall_seconds (driving into a wall the
// odometry does not know about). Blocked (the bumper): it first backs off backoff_distance at
// backoff_speed along its heading (stopping early if blocked again or after twice the time
// that takes), so the next path does not start pressed against the obstacle, and keeps the
// contact point, contact_distance ahead of (or behind, when reversing) the pose estimate at
// the bump: the caller may tell the map (a robot pressed against a wall fails every task
// whose path starts towards it). Commands change by at most max_accel / max_turn_accel per
// second (the base's limits), so the robot never jumps from 0 to full speed.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "drive.h"
#include "geometry/planar_pose.h"

namespace comap::slave {

struct FollowerOptions {
  double max_speed = 0.5;            // m/s
  double max_turn_rate = 1.0;        // rad/s
  double max_accel = 0.5;            // m/s^2
  double max_turn_accel = 2.0;       // rad/s^2
  double heading_gain = 2.0;         // 1/s
  double turn_in_place_above = 0.6;  // rad (~35 deg)
  double waypoint_tolerance = 0.2;   // m
  double goal_tolerance = 0.08;      // m
  double yaw_tolerance = 0.05;       // rad (~3 deg)
  double approach_time = 1.0;        // s
  double stall_seconds = 8.0;
  double stall_distance = 0.1;     // m
  double backoff_distance = 0.15;  // m
  double backoff_speed = 0.1;      // m/s
  double contact_distance = 0.3;   // m from the base's centre (its radius and 5 cm)

  void validate() const;
};

enum class FollowState { idle, driving, arrived, failed };
const char* to_string(FollowState state);

class PathFollower {
 public:
  explicit PathFollower(const FollowerOptions& options = {});

  // A new path (replaces any current one): waypoints in the world frame, then the target yaw.
  void start(std::vector<Eigen::Vector2d> waypoints, double target_yaw);
  void stop();
  // One control step of dt seconds: reads the estimate, sends one command. Returns the state.
  FollowState step(Drive& drive, double dt);

  FollowState state() const { return state_; }
  // Where the last failure touched an obstacle (world xy, estimate frame); none when the last
  // failure was a stall or there was none since start().
  const std::optional<Eigen::Vector2d>& contact() const { return contact_; }
  std::size_t next_waypoint() const { return next_; }

 private:
  void send(Drive& drive, DriveCommand wanted, double dt);

  FollowerOptions options_;
  std::vector<Eigen::Vector2d> waypoints_;
  double target_yaw_ = 0.0;
  std::size_t next_ = 0;
  bool at_goal_ = false;
  FollowState state_ = FollowState::idle;
  DriveCommand last_;
  double best_distance_ = 0.0, since_progress_ = 0.0;
  bool backing_off_ = false;
  Eigen::Vector2d bump_at_ = Eigen::Vector2d::Zero();
  double backoff_time_ = 0.0, backoff_direction_ = -1.0;
  std::optional<Eigen::Vector2d> contact_;
};

}  // namespace comap::slave
