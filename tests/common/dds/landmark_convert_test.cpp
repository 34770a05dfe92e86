#include "dds/landmark_convert.h"

#include <gtest/gtest.h>

namespace comap::dds {
namespace landmark_convert_test {

TEST(LandmarkConvert, AnEntryCrossesTheWireUnchangedButForTheMastersWeight) {
  map::LandmarkPatch p;
  p.id = 7;
  p.landmark_class = "door";
  p.position = {1.5, -2.25, 1.05};
  p.normal = {0, -1, 0};
  for (int c = 0; c < 4; ++c) p.corners[c] = Eigen::Vector3d(c, 2.0 * c, 3.0 * c);
  p.size = {0.9, 2.1};
  p.colour_rgb = {200, 30, 40};
  p.visibility = 0.875;  // exact in float
  p.observations = 12;
  p.weight = 3.5;
  p.last_seen_ns = 1'767'225'600'000'000'123;
  const map::LandmarkPatch q = from_wire(to_wire(p));
  EXPECT_EQ(q.id, p.id);
  EXPECT_EQ(q.landmark_class, p.landmark_class);
  EXPECT_EQ(q.position, p.position);
  EXPECT_EQ(q.normal, p.normal);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(q.corners[c], p.corners[c]);
  EXPECT_EQ(q.size, p.size);
  EXPECT_EQ(q.colour_rgb, p.colour_rgb);
  EXPECT_EQ(q.visibility, p.visibility);
  EXPECT_EQ(q.observations, p.observations);
  EXPECT_EQ(q.last_seen_ns, p.last_seen_ns);
  EXPECT_EQ(q.weight, 0.0);
}

TEST(LandmarkConvert, AClassNameLongerThanTheBoundIsCutNotOverrun) {
  map::LandmarkPatch p;
  p.landmark_class = std::string(100, 'x');
  const auto msg = to_wire(p);
  EXPECT_EQ(from_wire(msg).landmark_class, std::string(sizeof msg.landmark_class - 1, 'x'));
}

}  // namespace landmark_convert_test
}  // namespace comap::dds
