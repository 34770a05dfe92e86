#include "path_follower.h"

#include <gtest/gtest.h>

#include <cmath>

namespace comap::slave {
namespace path_follower_test {

// An ideal unicycle that records the largest commands it got; blocked beyond x = wall_x.
class FakeDrive : public Drive {
 public:
  geometry::Pose2 pose;
  double wall_x = 1e9;
  double max_v = 0.0, max_w = 0.0;
  bool is_blocked = false;
  DriveCommand last;

  geometry::Pose2 estimate() const override { return pose; }
  void command(const DriveCommand& c) override {
    last = c;
    max_v = std::max(max_v, std::abs(c.v));
    max_w = std::max(max_w, std::abs(c.w));
  }
  bool blocked() const override { return is_blocked; }
  void advance(double dt) {
    const double mid = pose.yaw + 0.5 * last.w * dt;
    geometry::Pose2 next = pose;
    next.x += last.v * dt * std::cos(mid);
    next.y += last.v * dt * std::sin(mid);
    next.yaw = geometry::wrap_angle(pose.yaw + last.w * dt);
    if (next.x > wall_x) {
      is_blocked = true;
      return;
    }
    is_blocked = false;
    pose = next;
  }
};

FollowState run(PathFollower& f, FakeDrive& d, double seconds, double dt = 0.1) {
  FollowState s = f.state();
  for (double t = 0; t < seconds; t += dt) {
    s = f.step(d, dt);
    if (s == FollowState::arrived || s == FollowState::failed) break;
    d.advance(dt);
  }
  return s;
}

TEST(PathFollower, ReachesTheGoalAndItsYawWithinTheLimits) {
  FollowerOptions o;
  PathFollower f(o);
  FakeDrive d;
  d.pose = {0.0, 0.0, 0.0};
  // An L: east 3 m, then north 2 m, facing west at the end.
  f.start({{1.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}, {3.0, 1.0}, {3.0, 2.0}}, geometry::kPi);
  ASSERT_EQ(run(f, d, 60.0), FollowState::arrived);
  EXPECT_NEAR(d.pose.x, 3.0, o.goal_tolerance);
  EXPECT_NEAR(d.pose.y, 2.0, o.goal_tolerance);
  EXPECT_LT(std::abs(geometry::wrap_angle(d.pose.yaw - geometry::kPi)), o.yaw_tolerance);
  EXPECT_LE(d.max_v, o.max_speed + 1e-12);
  EXPECT_LE(d.max_w, o.max_turn_rate + 1e-12);
  EXPECT_GT(d.max_v, 0.9 * o.max_speed);  // it did drive at speed on the straight parts
}

TEST(PathFollower, TurnsOnTheSpotTowardsAWaypointBehindIt) {
  PathFollower f;
  FakeDrive d;
  d.pose = {0.0, 0.0, 0.0};
  f.start(std::vector<Eigen::Vector2d>{Eigen::Vector2d(-2.0, 0.0)}, 0.0);
  for (int k = 0; k < 5; ++k) {
    f.step(d, 0.1);
    EXPECT_EQ(d.last.v, 0.0);
    d.advance(0.1);
  }
  EXPECT_EQ(run(f, d, 60.0), FollowState::arrived);
  EXPECT_NEAR(d.pose.x, -2.0, 0.1);
}

TEST(PathFollower, ReportsFailureWhenTheDriveIsBlocked) {
  PathFollower f;
  FakeDrive d;
  d.wall_x = 1.0;
  f.start(std::vector<Eigen::Vector2d>{Eigen::Vector2d(3.0, 0.0)}, 0.0);
  EXPECT_EQ(run(f, d, 60.0), FollowState::failed);
  EXPECT_LE(d.pose.x, 1.0);
  EXPECT_EQ(d.last.v, 0.0);
}

TEST(PathFollower, BacksOffABumpAndSaysWhereItTouched) {
  FollowerOptions o;
  o.backoff_distance = 0.15;
  PathFollower f(o);
  FakeDrive d;
  d.wall_x = 1.0;
  f.start(std::vector<Eigen::Vector2d>{Eigen::Vector2d(3.0, 0.0)}, 0.0);
  ASSERT_EQ(run(f, d, 60.0), FollowState::failed);
  // It backed off the wall along its heading, and the contact is ahead of where it bumped.
  EXPECT_LE(d.pose.x, 1.0 - 0.15 + 1e-6);
  EXPECT_GT(d.pose.x, 1.0 - 0.15 - 0.1);
  EXPECT_NEAR(d.pose.y, 0.0, 1e-9);
  ASSERT_TRUE(f.contact().has_value());
  EXPECT_NEAR(f.contact()->x(), 1.0 + o.contact_distance, 0.06);
  EXPECT_EQ(d.last.v, 0.0);
  // A stall is no contact.
  f.start(std::vector<Eigen::Vector2d>{Eigen::Vector2d(3.0, 0.0)}, 0.0);
  EXPECT_FALSE(f.contact().has_value());
}

TEST(PathFollower, ReportsFailureWithoutProgress) {
  FollowerOptions o;
  o.stall_seconds = 3.0;
  PathFollower f(o);
  FakeDrive d;
  f.start(std::vector<Eigen::Vector2d>{Eigen::Vector2d(3.0, 0.0)}, 0.0);
  // The wheels spin, the robot does not move (its estimate never changes).
  FollowState s = FollowState::driving;
  for (int k = 0; k < 100 && s == FollowState::driving; ++k) s = f.step(d, 0.1);
  EXPECT_EQ(s, FollowState::failed);
  EXPECT_FALSE(f.contact().has_value());
}

TEST(PathFollower, RejectsBadOptions) {
  FollowerOptions o;
  o.max_speed = 0.0;
  EXPECT_THROW(PathFollower{o}, std::invalid_argument);
}

}  // namespace path_follower_test
}  // namespace comap::slave
