#include "simulated_drive.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace simulated_drive_test {

TEST(SimulatedDrive, StopsAtAWallAndReportsBlocked) {
  const World w = parse_world(testing::kRoomYaml, "room");
  SimulatedDriveOptions o;
  SimulatedDrive d(w, {8.0, 3.0, 0.0}, o, 1);
  bool refused = false;
  for (int k = 0; k < 100 && !refused; ++k) refused = !d.advance(0.5, 0.0, 0.1);
  ASSERT_TRUE(refused);
  EXPECT_TRUE(d.blocked());
  // The east wall's inner face is x = 10 (the door leaf 1 cm proud of it): the body stops
  // within one sub-step of touching it.
  EXPECT_LT(d.truth().x + o.robot_radius, 10.0);
  EXPECT_GT(d.truth().x + o.robot_radius, 10.0 - 0.01 - o.max_step - 1e-9);
  // Turning on the spot is always possible; driving away clears the block.
  EXPECT_TRUE(d.advance(0.0, 1.0, 0.5));
  EXPECT_TRUE(d.advance(-0.3, 0.0, 0.5));
  EXPECT_FALSE(d.blocked());
}

TEST(SimulatedDrive, ExactOdometryWithoutDriftAndDriftGrowsWithDistance) {
  const World w = parse_world(testing::kRoomYaml, "room");
  SimulatedDriveOptions o;
  o.drift_scale = 0.0;
  SimulatedDrive exact(w, {1.0, 3.0, 0.0}, o, 7);
  for (int k = 0; k < 100; ++k) exact.advance(0.5, 0.2 * std::sin(k * 0.1), 0.1);
  EXPECT_NEAR(exact.estimate().x, exact.truth().x, 1e-12);
  EXPECT_NEAR(exact.estimate().y, exact.truth().y, 1e-12);
  EXPECT_NEAR(exact.estimate().yaw, exact.truth().yaw, 1e-12);
  // With drift, over many robots (seeds): the mean error after 8 m is of the model's size
  // (2 % scale: 16 cm 1-sigma along track), not zero and not metres.
  o.drift_scale = 1.0;
  double sum = 0.0;
  const int robots = 200;
  for (int s = 0; s < robots; ++s) {
    SimulatedDrive d(w, {1.0, 3.0, 0.0}, o, 100 + s);
    for (int k = 0; k < 160; ++k) d.advance(0.5, 0.0, 0.1);
    ASSERT_NEAR(d.distance(), 8.0, 1e-9);
    sum += std::hypot(d.estimate().x - d.truth().x, d.estimate().y - d.truth().y);
  }
  const double mean = sum / robots;
  EXPECT_GT(mean, 0.05);
  EXPECT_LT(mean, 0.4);
}

TEST(SimulatedDrive, BodyCollisionKnowsSolidsAndTheFootprint) {
  const World w = parse_world(testing::kRoomYaml, "room");
  EXPECT_FALSE(body_collides(w, 5.0, 3.0, 0.25, 0.1, 1.0));
  EXPECT_TRUE(body_collides(w, 5.0, 1.0, 0.25, 0.1, 1.0));  // the extinguisher
  EXPECT_TRUE(body_collides(w, 0.1, 3.0, 0.25, 0.1, 1.0));  // the west wall
  EXPECT_TRUE(body_collides(w, 2.0, 5.0, 0.25, 0.1, 1.0));  // the crate
}

}  // namespace simulated_drive_test
}  // namespace comap::sim
