#include "exploration/task_allocation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace comap::master::exploration {
namespace task_allocation_test {

constexpr int kWidth = 100;  // grid cells along x of the fake cost fields

ScanCandidate candidate(double x, double y, std::vector<int> visible) {
  ScanCandidate c;
  c.pose = {x, y, 0.0};
  c.cell = {static_cast<int>(x * 10), static_cast<int>(y * 10)};
  c.visible = std::move(visible);
  return c;
}

// A cost field that is the Euclidean distance from (x, y) (grid of 0.1 m, kWidth x kWidth).
std::vector<double> field_from(double x, double y) {
  std::vector<double> f(kWidth * kWidth);
  for (int iy = 0; iy < kWidth; ++iy)
    for (int ix = 0; ix < kWidth; ++ix)
      f[iy * kWidth + ix] = std::hypot(ix * 0.1 - x, iy * 0.1 - y);
  return f;
}

std::vector<int> range(int a, int b) {
  std::vector<int> v;
  for (int i = a; i < b; ++i) v.push_back(i);
  return v;
}

AllocationOptions options() {
  AllocationOptions o;
  o.min_gain_cells = 10;
  return o;
}

TEST(TaskAllocation, NeverTwoRobotsOnTheSameOrOverlappingTargetsOnRandomInstances) {
  for (const Allocator a : {Allocator::coordinated, Allocator::greedy})
    for (std::uint32_t seed = 1; seed <= 60; ++seed) {
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> pos(0.5, 9.5);
      std::vector<ScanCandidate> cands;
      // Clustered candidates: many closer than min_separation to each other, some identical.
      for (int k = 0; k < 30; ++k) {
        const double x = pos(rng), y = pos(rng);
        for (int j = 0; j < 3; ++j) {
          const double dx = (rng() % 5) * 0.2, dy = (rng() % 3) * 0.2;
          const int first = static_cast<int>(rng() % 500);
          cands.push_back(candidate(std::min(9.9, x + dx), std::min(9.9, y + dy),
                                    range(first, first + 10 + static_cast<int>(rng() % 80))));
        }
      }
      const int robots = 1 + static_cast<int>(rng() % 8);
      std::vector<std::vector<double>> fields;
      for (int r = 0; r < robots; ++r) fields.push_back(field_from(pos(rng), pos(rng)));
      std::vector<AllocationRobot> bidders(robots);
      for (int r = 0; r < robots; ++r) {
        bidders[r].cost = &fields[r];
        bidders[r].current = static_cast<int>(rng() % cands.size());
      }
      const std::vector<geometry::Pose2> fixed{{pos(rng), pos(rng), 0.0}};
      const auto choice = allocate(a, cands, kWidth, bidders, fixed, {}, options());
      ASSERT_EQ(choice.size(), static_cast<std::size_t>(robots));
      for (int r = 0; r < robots; ++r) {
        if (choice[r] < 0) continue;
        EXPECT_FALSE(targets_overlap(cands[choice[r]].pose, fixed[0], options().min_separation));
        for (int q = r + 1; q < robots; ++q) {
          if (choice[q] < 0) continue;
          EXPECT_NE(choice[r], choice[q]) << to_string(a) << " seed " << seed;
          EXPECT_FALSE(targets_overlap(cands[choice[r]].pose, cands[choice[q]].pose,
                                       options().min_separation))
              << to_string(a) << " seed " << seed << " robots " << r << ", " << q;
        }
      }
    }
}

TEST(TaskAllocation, CoordinatedSpreadsOverRoomsWhereGreedyFollowsTheNearestView) {
  // Two robots at the west end; two views of room A (the same unknown cells) 1.5 m apart near
  // them, one view of room B farther east.
  const std::vector<ScanCandidate> cands{candidate(2.0, 2.0, range(0, 200)),
                                         candidate(3.5, 2.0, range(0, 200)),
                                         candidate(7.0, 2.0, range(1000, 1200))};
  const auto f1 = field_from(1.0, 2.0), f2 = field_from(1.0, 3.0);
  const std::vector<AllocationRobot> robots{{&f1, -1}, {&f2, -1}};
  const auto greedy = allocate(Allocator::greedy, cands, kWidth, robots, {}, {}, options());
  EXPECT_EQ(greedy, (std::vector<int>{0, 1}));  // both scan room A
  const auto coord = allocate(Allocator::coordinated, cands, kWidth, robots, {}, {}, options());
  ASSERT_EQ(coord.size(), 2u);
  EXPECT_TRUE((coord == std::vector<int>{0, 2}) || (coord == std::vector<int>{2, 0}))
      << coord[0] << " " << coord[1];
}

TEST(TaskAllocation, CellsClaimedByFixedTargetsAreWorthNothingToTheCoordinatedAuction) {
  const std::vector<ScanCandidate> cands{candidate(2.0, 2.0, range(0, 200)),
                                         candidate(8.0, 8.0, range(500, 520))};
  const auto f = field_from(2.0, 2.0);
  const std::vector<AllocationRobot> robots{{&f, -1}};
  EXPECT_EQ(allocate(Allocator::coordinated, cands, kWidth, robots, {}, {}, options()),
            std::vector<int>{0});
  // Another robot (fixed, 3 m away) already scans cells 0..199: the far, small view wins.
  EXPECT_EQ(allocate(Allocator::coordinated, cands, kWidth, robots, {{5.0, 5.0, 0.0}},
                     range(0, 200), options()),
            std::vector<int>{1});
}

TEST(TaskAllocation, ParsesItsNames) {
  EXPECT_EQ(parse_allocator("greedy"), Allocator::greedy);
  EXPECT_EQ(parse_allocator("coordinated"), Allocator::coordinated);
  EXPECT_THROW(parse_allocator("hungarian"), std::invalid_argument);
}

}  // namespace task_allocation_test
}  // namespace comap::master::exploration
