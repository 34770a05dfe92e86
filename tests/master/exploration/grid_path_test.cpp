#include "exploration/grid_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace comap::master::exploration {
namespace grid_path_test {

// A random grid: blocked cells with probability p, the others cost 1..3.
CostGrid random_grid(int nx, int ny, double p, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  CostGrid g;
  g.nx = nx;
  g.ny = ny;
  g.cost.resize(static_cast<std::size_t>(nx) * ny);
  for (auto& c : g.cost)
    c = u(rng) < p ? std::numeric_limits<float>::infinity()
                   : static_cast<float>(1.0 + 2.0 * u(rng));
  return g;
}

// Brute force: Bellman-Ford relaxation of every allowed step until nothing changes, written
// from the step rule alone (grid_path.h), independent of the priority queues.
std::vector<double> brute_force(const CostGrid& g, const Eigen::Vector2i& s, double res) {
  std::vector<double> d(g.cost.size(), std::numeric_limits<double>::infinity());
  if (!g.traversable(s.x(), s.y())) return d;
  d[s.y() * g.nx + s.x()] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const double here = d[y * g.nx + x];
        if (!std::isfinite(here)) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (!dx && !dy) continue;
            if (!g.traversable(x + dx, y + dy)) continue;
            if (dx && dy && (!g.traversable(x + dx, y) || !g.traversable(x, y + dy))) continue;
            const double step = std::hypot(dx, dy) * res * 0.5 *
                                (g.cost[y * g.nx + x] + g.cost[(y + dy) * g.nx + x + dx]);
            double& to = d[(y + dy) * g.nx + x + dx];
            if (here + step < to - 1e-12) {
              to = here + step;
              changed = true;
            }
          }
      }
  }
  return d;
}

TEST(GridPath, AStarAndTheCostFieldEqualBruteForceOnRandomGrids) {
  const double res = 0.1;
  int compared = 0, unreachable = 0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const CostGrid g = random_grid(12, 9, 0.25, seed);
    std::mt19937 rng(seed * 7);
    Eigen::Vector2i s, t;
    do s = {static_cast<int>(rng() % 12), static_cast<int>(rng() % 9)};
    while (!g.traversable(s.x(), s.y()));
    const auto truth = brute_force(g, s, res);
    const auto field = cost_field(g, s, res);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (std::isfinite(truth[i]))
        ASSERT_NEAR(field[i], truth[i], 1e-9) << "seed " << seed << " cell " << i;
      else
        ASSERT_FALSE(std::isfinite(field[i]));
    }
    for (int k = 0; k < 5; ++k) {
      t = {static_cast<int>(rng() % 12), static_cast<int>(rng() % 9)};
      if (!g.traversable(t.x(), t.y())) continue;
      const auto path = astar(g, s, t, res);
      const double best = truth[t.y() * g.nx + t.x()];
      if (!std::isfinite(best)) {
        EXPECT_FALSE(path.has_value());
        ++unreachable;
        continue;
      }
      ASSERT_TRUE(path.has_value());
      EXPECT_NEAR(path->cost, best, 1e-9) << "seed " << seed;
      // The path is made of allowed steps and costs what it says.
      ASSERT_EQ(path->cells.front(), s);
      ASSERT_EQ(path->cells.back(), t);
      double sum = 0.0;
      for (std::size_t i = 1; i < path->cells.size(); ++i) {
        const Eigen::Vector2i a = path->cells[i - 1], b = path->cells[i];
        const Eigen::Vector2i d = b - a;
        ASSERT_LE(d.cwiseAbs().maxCoeff(), 1);
        ASSERT_TRUE(g.traversable(b.x(), b.y()));
        if (d.x() && d.y()) {
          ASSERT_TRUE(g.traversable(a.x() + d.x(), a.y()));
          ASSERT_TRUE(g.traversable(a.x(), a.y() + d.y()));
        }
        sum += d.cast<double>().norm() * res * 0.5 *
               (g.cost[a.y() * g.nx + a.x()] + g.cost[b.y() * g.nx + b.x()]);
      }
      EXPECT_NEAR(sum, path->cost, 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 60);  // the comparison really ran on many pairs
  (void)unreachable;
}

TEST(GridPath, NoCornerCuttingAndBlockedEndsHaveNoPath) {
  // . #
  // # .   the two free cells touch only diagonally between two blocked ones.
  CostGrid g;
  g.nx = 2;
  g.ny = 2;
  const float inf = std::numeric_limits<float>::infinity();
  g.cost = {1.0f, inf, inf, 1.0f};
  EXPECT_FALSE(astar(g, {0, 0}, {1, 1}, 1.0).has_value());
  EXPECT_FALSE(astar(g, {0, 0}, {1, 0}, 1.0).has_value());
  g.cost = {1.0f, 1.0f, inf, 1.0f};
  const auto p = astar(g, {0, 0}, {1, 1}, 1.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->cost, 2.0, 1e-12);  // around the corner, not across it
}

TEST(GridPath, NearestTraversableSearchesOutwards) {
  CostGrid g;
  g.nx = 5;
  g.ny = 5;
  g.cost.assign(25, std::numeric_limits<float>::infinity());
  g.cost[4 * 5 + 4] = 1.0f;
  EXPECT_FALSE(nearest_traversable(g, {0, 0}, 3).has_value());
  const auto c = nearest_traversable(g, {0, 0}, 4);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(*c, Eigen::Vector2i(4, 4));
}

}  // namespace grid_path_test
}  // namespace comap::master::exploration
