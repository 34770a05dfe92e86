#include "exploration/frontiers.h"

#include <gtest/gtest.h>

#include <set>

namespace comap::master::exploration {
namespace frontiers_test {

// A grid from text rows (row 0 at the top = the highest y): '.' free, '#' occupied, '?' unknown.
OccupancyGrid from_rows(const std::vector<std::string>& rows) {
  GridOptions o;
  o.resolution = 1.0;
  o.width = static_cast<double>(rows[0].size());
  o.height = static_cast<double>(rows.size());
  OccupancyGrid g(o);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t x = 0; x < rows[r].size(); ++x) {
      const int y = static_cast<int>(rows.size() - 1 - r);
      const char ch = rows[r][x];
      g.set(static_cast<int>(x), y,
            ch == '.'   ? CellState::free
            : ch == '#' ? CellState::occupied
                        : CellState::unknown);
    }
  return g;
}

std::set<std::pair<int, int>> cells_of(const Frontier& f) {
  std::set<std::pair<int, int>> s;
  for (const auto& c : f.cells) s.insert({c.x(), c.y()});
  return s;
}

TEST(Frontiers, TheFreeCellsNextToUnknownFormOneClusterPerConnectedRun) {
  const auto g = from_rows({
      "#######",
      "#...???",
      "#...???",
      "#...###",
      "#######",
  });
  const auto fs = extract_frontiers(g, 1);
  ASSERT_EQ(fs.size(), 1u);
  // Column x = 3 at rows y = 3 and 2 (rows 1 and 2 of the text) touch the unknown.
  EXPECT_EQ(cells_of(fs[0]), (std::set<std::pair<int, int>>{{3, 3}, {3, 2}}));
  EXPECT_NEAR(fs[0].centroid.x(), 3.5, 1e-9);
  EXPECT_NEAR(fs[0].centroid.y(), 3.0, 1e-9);
}

TEST(Frontiers, OccupiedCellsAreNoFrontierAndSeparateRunsAreSeparateClusters) {
  const auto g = from_rows({
      "?????????",
      "#.......#",
      "#.......#",
      "#########",
  });
  // Every free cell of the top row touches the unknown above: one cluster of 7.
  auto fs = extract_frontiers(g, 1);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].cells.size(), 7u);

  const auto g2 = from_rows({
      "??#####??",
      "#..###..#",
      "#.......#",
      "#########",
  });
  // Only (1,2) and (7,2) have unknown above them; (2,2) and (6,2) lie under walls.
  fs = extract_frontiers(g2, 1);
  ASSERT_EQ(fs.size(), 2u);
  EXPECT_EQ(fs[0].cells.size() + fs[1].cells.size(), 2u);
  // min_cells drops the small ones.
  EXPECT_TRUE(extract_frontiers(g2, 2).empty());
}

TEST(Frontiers, DiagonalUnknownDoesNotMakeAFrontierButDiagonalFrontiersJoin) {
  const auto g = from_rows({
      "?####",
      "#...#",
      "#####",
  });
  EXPECT_FALSE(is_frontier_cell(g, 1, 1));  // the unknown is only diagonal
  EXPECT_TRUE(extract_frontiers(g, 1).empty());
  const auto g2 = from_rows({
      "?#???",
      ".?..#",
      "#.#.#",
      "#####",
  });
  // Frontier cells: (0,2) (unknown above), (2,2) (above and left), (3,2) (above), (1,1)
  // (above); (3,1) has only free and occupied neighbours. (0,2)-(1,1)-(2,2) join diagonally.
  const auto fs = extract_frontiers(g2, 1);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(cells_of(fs[0]), (std::set<std::pair<int, int>>{{0, 2}, {2, 2}, {3, 2}, {1, 1}}));
  EXPECT_FALSE(is_frontier_cell(g2, 3, 1));
}

}  // namespace frontiers_test
}  // namespace comap::master::exploration
