#include "grid_path.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace comap::master::exploration {

namespace grid_path_detail {

constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// Calls visit(neighbour_index, step_cost) for each allowed step from cell (x, y).
template <typename Visit>
void for_each_step(const CostGrid& g, int x, int y, double resolution, Visit&& visit) {
  const float here = g.cost[y * g.nx + x];
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (!g.traversable(nx, ny)) continue;
    if (k >= 4 && (!g.traversable(x + kDx[k], y) || !g.traversable(x, y + kDy[k]))) continue;
    const double len = (k >= 4 ? std::sqrt(2.0) : 1.0) * resolution;
    visit(ny * g.nx + nx, len * 0.5 * (here + g.cost[ny * g.nx + nx]));
  }
}

double octile(const Eigen::Vector2i& a, const Eigen::Vector2i& b, double resolution) {
  const double dx = std::abs(a.x() - b.x()), dy = std::abs(a.y() - b.y());
  return resolution * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
}

}  // namespace grid_path_detail

std::optional<GridPath> astar(const CostGrid& g, const Eigen::Vector2i& start,
                              const Eigen::Vector2i& goal, double resolution) {
  using namespace grid_path_detail;
  if (!g.traversable(start.x(), start.y()) || !g.traversable(goal.x(), goal.y()))
    return std::nullopt;
  struct Node {
    double g = std::numeric_limits<double>::infinity();
    int parent = -1;
    bool closed = false;
  };
  std::vector<Node> nodes(g.cost.size());
  using Item = std::pair<double, int>;  // f, cell
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int s = start.y() * g.nx + start.x(), t = goal.y() * g.nx + goal.x();
  nodes[s].g = 0.0;
  open.push({octile(start, goal, resolution), s});
  while (!open.empty()) {
    const int c = open.top().second;
    open.pop();
    if (nodes[c].closed) continue;
    nodes[c].closed = true;
    if (c == t) break;
    const int x = c % g.nx, y = c / g.nx;
    for_each_step(g, x, y, resolution, [&](int nb, double step) {
      const double v = nodes[c].g + step;
      if (v < nodes[nb].g) {
        nodes[nb].g = v;
        nodes[nb].parent = c;
        open.push({v + octile(Eigen::Vector2i(nb % g.nx, nb / g.nx), goal, resolution), nb});
      }
    });
  }
  if (!nodes[t].closed) return std::nullopt;
  std::size_t length = 0;
  for (int c = t; c != -1; c = nodes[c].parent) ++length;
  GridPath path;
  path.cost = nodes[t].g;
  path.cells.resize(length);
  std::size_t k = length;
  for (int c = t; c != -1; c = nodes[c].parent)
    path.cells[--k] = Eigen::Vector2i(c % g.nx, c / g.nx);
  return path;
}

std::vector<double> cost_field(const CostGrid& g, const Eigen::Vector2i& start, double resolution) {
  using namespace grid_path_detail;
  std::vector<double> best(g.cost.size(), std::numeric_limits<double>::infinity());
  if (!g.traversable(start.x(), start.y())) return best;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int s = start.y() * g.nx + start.x();
  best[s] = 0.0;
  open.push({0.0, s});
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > best[c]) continue;
    for_each_step(g, c % g.nx, c / g.nx, resolution, [&](int nb, double step) {
      if (d + step < best[nb]) {
        best[nb] = d + step;
        open.push({best[nb], nb});
      }
    });
  }
  return best;
}

std::optional<Eigen::Vector2i> nearest_traversable(const CostGrid& g, const Eigen::Vector2i& c,
                                                   int max_cells) {
  for (int r = 0; r <= max_cells; ++r) {
    std::optional<Eigen::Vector2i> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        if (!g.traversable(c.x() + dx, c.y() + dy)) continue;
        const double d = dx * dx + dy * dy;
        if (d < best_d) {
          best_d = d;
          best = Eigen::Vector2i(c.x() + dx, c.y() + dy);
        }
      }
    if (best) return best;
  }
  return std::nullopt;
}

}  // namespace comap::master::exploration
