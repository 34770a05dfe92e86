#include "path_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace comap::slave {

void FollowerOptions::validate() const {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0))
      throw std::invalid_argument(std::string("path follower: ") + name + " must be > 0");
  };
  positive(max_speed, "max_speed");
  positive(max_turn_rate, "max_turn_rate");
  positive(max_accel, "max_accel");
  positive(max_turn_accel, "max_turn_accel");
  positive(heading_gain, "heading_gain");
  positive(turn_in_place_above, "turn_in_place_above");
  positive(waypoint_tolerance, "waypoint_tolerance");
  positive(goal_tolerance, "goal_tolerance");
  positive(yaw_tolerance, "yaw_tolerance");
  positive(approach_time, "approach_time");
  positive(stall_seconds, "stall_seconds");
  positive(stall_distance, "stall_distance");
  if (!(backoff_distance >= 0.0))
    throw std::invalid_argument("path follower: backoff_distance must be >= 0");
  positive(backoff_speed, "backoff_speed");
  positive(contact_distance, "contact_distance");
}

const char* to_string(FollowState s) {
  switch (s) {
    case FollowState::idle:
      return "idle";
    case FollowState::driving:
      return "driving";
    case FollowState::arrived:
      return "arrived";
    case FollowState::failed:
      return "failed";
  }
  return "?";
}

PathFollower::PathFollower(const FollowerOptions& options) : options_(options) {
  options_.validate();
}

void PathFollower::start(std::vector<Eigen::Vector2d> waypoints, double target_yaw) {
  waypoints_ = std::move(waypoints);
  target_yaw_ = target_yaw;
  next_ = 0;
  at_goal_ = false;
  state_ = FollowState::driving;
  best_distance_ = std::numeric_limits<double>::infinity();
  since_progress_ = 0.0;
  backing_off_ = false;
  contact_.reset();
}

void PathFollower::stop() {
  waypoints_.clear();
  backing_off_ = false;
  state_ = FollowState::idle;
}

void PathFollower::send(Drive& drive, DriveCommand wanted, double dt) {
  const double dv = options_.max_accel * dt, dw = options_.max_turn_accel * dt;
  wanted.v = std::clamp(wanted.v, last_.v - dv, last_.v + dv);
  wanted.w = std::clamp(wanted.w, last_.w - dw, last_.w + dw);
  wanted.v = std::clamp(wanted.v, -options_.max_speed, options_.max_speed);
  wanted.w = std::clamp(wanted.w, -options_.max_turn_rate, options_.max_turn_rate);
  last_ = wanted;
  drive.command(wanted);
}

FollowState PathFollower::step(Drive& drive, double dt) {
  if (state_ != FollowState::driving) {
    if (std::abs(last_.v) > 0.0 || std::abs(last_.w) > 0.0) send(drive, {}, dt);
    return state_;
  }
  const geometry::Pose2 p = drive.estimate();
  const auto fail = [&] {
    state_ = FollowState::failed;
    backing_off_ = false;
    last_ = {};
    drive.command({});
    return state_;
  };
  if (backing_off_) {
    backoff_time_ += dt;
    const bool far = (Eigen::Vector2d(p.x, p.y) - bump_at_).norm() >= options_.backoff_distance;
    if (far || drive.blocked() ||
        backoff_time_ > 2.0 * options_.backoff_distance / options_.backoff_speed + 1.0)
      return fail();
    // Straight back (or ahead, after a bump while reversing), no turn: the way it came is free.
    send(drive, {backoff_direction_ * options_.backoff_speed, 0.0}, dt);
    return state_;
  }
  if (drive.blocked()) {
    const double dir = last_.v < 0.0 ? -1.0 : 1.0;
    contact_ = Eigen::Vector2d(p.x, p.y) +
               dir * options_.contact_distance * Eigen::Vector2d(std::cos(p.yaw), std::sin(p.yaw));
    if (!(options_.backoff_distance > 0.0)) return fail();
    backing_off_ = true;
    bump_at_ = {p.x, p.y};
    backoff_time_ = 0.0;
    backoff_direction_ = -dir;
    last_ = {};  // the base stopped at the bump
    send(drive, {backoff_direction_ * options_.backoff_speed, 0.0}, dt);
    return state_;
  }
  const Eigen::Vector2d at(p.x, p.y);
  // Pass the waypoints already within tolerance (never the last one).
  while (next_ + 1 < waypoints_.size() &&
         (waypoints_[next_] - at).norm() < options_.waypoint_tolerance) {
    ++next_;
    best_distance_ = std::numeric_limits<double>::infinity();  // progress towards the new one
  }
  const bool last = next_ + 1 >= waypoints_.size();
  const double distance = waypoints_.empty() ? 0.0 : (waypoints_[next_] - at).norm();
  if (waypoints_.empty() || at_goal_ || (last && distance < options_.goal_tolerance)) {
    // At the goal (once reached, it stays reached): turn to the target yaw.
    at_goal_ = true;
    const double e = geometry::wrap_angle(target_yaw_ - p.yaw);
    if (std::abs(e) < options_.yaw_tolerance && std::abs(last_.w) < 0.2) {
      send(drive, {}, dt);
      state_ = FollowState::arrived;
      return state_;
    }
    const double w =
        std::clamp(options_.heading_gain * e, -options_.max_turn_rate, options_.max_turn_rate);
    send(drive, {0.0, w}, dt);
    return state_;
  }
  // Progress watch: the distance to the waypoint must shrink, turning on the spot included.
  if (distance < best_distance_ - options_.stall_distance) {
    best_distance_ = distance;
    since_progress_ = 0.0;
  } else {
    since_progress_ += dt;
    if (since_progress_ > options_.stall_seconds) return fail();
  }
  const Eigen::Vector2d d = waypoints_[next_] - at;
  const double e = geometry::wrap_angle(std::atan2(d.y(), d.x()) - p.yaw);
  DriveCommand c;
  if (std::abs(e) > options_.turn_in_place_above) {
    c.w = std::copysign(options_.max_turn_rate, e);
  } else {
    c.w = std::clamp(options_.heading_gain * e, -options_.max_turn_rate, options_.max_turn_rate);
    c.v = options_.max_speed * std::cos(e);
    if (last) c.v = std::min(c.v, distance / options_.approach_time);
  }
  send(drive, c, dt);
  return state_;
}

}  // namespace comap::slave
