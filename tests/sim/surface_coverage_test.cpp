#include "surface_coverage.h"

#include <gtest/gtest.h>

#include "test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace surface_coverage_test {

TEST(SurfaceCoverage, CountsCoveredSamplesOverTheReferenceUnion) {
  const World w = parse_world(testing::kRoomYaml, "room");
  SurfaceCoverage c(w);
  ASSERT_GT(c.num_samples(), 1000u);
  EXPECT_EQ(c.completeness(), 0.0);
  // The reference sees the floor; a run covers half of the floor and a bit of the ceiling.
  std::vector<Eigen::Vector3f> floor, half, ceiling;
  for (const auto& s : w.sample_surfaces(0.1)) {
    if (s.kind == SurfaceKind::floor) {
      floor.push_back(s.position);
      if (s.position.x() < 5.0f) half.push_back(s.position);
    }
    if (s.kind == SurfaceKind::ceiling && s.position.x() < 1.0f) ceiling.push_back(s.position);
  }
  // (A point covers the samples within 0.1 m: its own and the lattice neighbours, some on
  // the walls' bottom rows, hence the tolerances.)
  c.add_reference(floor);
  EXPECT_GE(c.num_reference(), floor.size());
  EXPECT_LT(c.num_reference(), floor.size() * 11 / 10);
  EXPECT_GE(c.cover(half), half.size());
  EXPECT_NEAR(c.completeness(), static_cast<double>(half.size()) / floor.size(), 0.05);
  EXPECT_EQ(c.cover(half), 0u);  // nothing new
  const double before = c.completeness();
  c.cover(ceiling);  // seen by the run only: joins the denominator
  EXPECT_GT(c.completeness(), before);
  EXPECT_NEAR(c.completeness(),
              static_cast<double>(half.size() + ceiling.size()) / (floor.size() + ceiling.size()),
              0.05);
  c.reset_covered();
  EXPECT_EQ(c.num_covered(), 0u);
  EXPECT_EQ(c.completeness(), 0.0);
}

TEST(SurfaceCoverage, ReferenceStationsStayInTheReachableFreeSpace) {
  const World w = parse_world(testing::kRoomYaml, "room");
  const auto stations =
      reference_stations(w, {5.0, 3.0}, 0.25, 1.5, 4, Eigen::Isometry3d::Identity());
  ASSERT_FALSE(stations.empty());
  EXPECT_EQ(stations.size() % 4, 0u);
  for (const auto& s : stations)
    EXPECT_FALSE(body_collides(w, s.translation().x(), s.translation().y(), 0.25, 0.1, 1.0));
}

}  // namespace surface_coverage_test
}  // namespace comap::sim
