#include "landmarks/landmark_map.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace landmark_map_test {

LandmarkObservation door_at(const Eigen::Vector3d& c) {
  LandmarkObservation o;
  o.landmark_class = "door";
  o.centre = c;
  o.normal = Eigen::Vector3d::UnitY();
  o.size = {0.9, 2.05};
  const Eigen::Vector3d hx(0.45, 0, 0), hz(0, 0, 1.025);
  o.corners = {c - hx + hz, c + hx + hz, c + hx - hz, c - hx - hz};
  o.colour_rgb = {180, 30, 35};
  o.visibility = 0.9;
  return o;
}

TEST(LandmarkMap, RepeatedObservationsOfOneDoorMergeIntoOnePatch) {
  LandmarkMap kb;
  const Eigen::Vector3d truth(5.0, 3.95, 1.025);
  const double noise[5][3] = {{0.03, -0.02, 0.01},
                              {-0.04, 0.01, 0.0},
                              {0.02, 0.03, -0.02},
                              {-0.01, -0.03, 0.02},
                              {0.0, 0.01, -0.01}};
  for (int i = 0; i < 5; ++i) {
    auto o = door_at(truth + Eigen::Vector3d(noise[i][0], noise[i][1], noise[i][2]));
    o.stamp_ns = i * 100;
    o.visibility = 0.8 + 0.02 * i;
    const auto u = kb.add(o);
    EXPECT_EQ(u.created, i == 0);
    EXPECT_EQ(u.id, 1u);
  }
  ASSERT_EQ(kb.patches().size(), 1u);
  const map::LandmarkPatch& p = kb.patches()[0];
  EXPECT_EQ(p.observations, 5u);
  EXPECT_LT((p.position - truth).norm(), 0.02);
  EXPECT_NEAR(p.visibility, 0.88, 1e-9);
  EXPECT_EQ(p.first_seen_ns, 0);
  EXPECT_EQ(p.last_seen_ns, 400);
  EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
}

TEST(LandmarkMap, OtherClassOrFarCentreMakesANewPatch) {
  LandmarkMap kb;
  kb.add(door_at({5, 4, 1}));
  kb.add(door_at({6.5, 4, 1}));  // the next door, 1.5 m away
  auto ext = door_at({5.1, 4, 1});
  ext.landmark_class = "fire_extinguisher";
  ext.size = {0.16, 0.55};
  kb.add(ext);
  EXPECT_EQ(kb.patches().size(), 3u);
  EXPECT_THROW(kb.add(LandmarkObservation{}), std::invalid_argument);
}

TEST(LandmarkMap, QueriesByClassAndNearAPoint) {
  LandmarkMap kb;
  kb.add(door_at({5, 4, 1}));
  kb.add(door_at({15, 4, 1}));
  auto ext = door_at({10, 6, 0.6});
  ext.landmark_class = "fire_extinguisher";
  kb.add(ext);
  EXPECT_EQ(kb.query("door").size(), 2u);
  EXPECT_EQ(kb.query("fire_extinguisher").size(), 1u);
  EXPECT_EQ(kb.query().size(), 3u);
  const auto near = kb.query("", Eigen::Vector3d(11, 5, 1), 5.0);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_EQ(near[0].landmark_class, "fire_extinguisher");
  EXPECT_EQ(kb.query("door", Eigen::Vector3d(11, 5, 1), 5.0).size(), 1u);
  const auto j = to_json(kb.patches());
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["class"], "door");
  EXPECT_EQ(j[0]["observations"], 1);
  EXPECT_EQ(j[0]["corners"].size(), 4u);
}

}  // namespace landmark_map_test
}  // namespace comap::master::landmarks
