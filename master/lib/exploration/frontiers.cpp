#include "frontiers.h"

namespace comap::master::exploration {

bool is_frontier_cell(const OccupancyGrid& g, int ix, int iy) {
  if (g.state(ix, iy) != CellState::free) return false;
  constexpr int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) {
    const int x = ix + dx[k], y = iy + dy[k];
    if (g.contains(x, y) && g.state(x, y) == CellState::unknown) return true;
  }
  return false;
}

std::vector<Frontier> extract_frontiers(const OccupancyGrid& g, int min_cells) {
  const int nx = g.nx(), ny = g.ny();
  std::vector<std::uint8_t> mark(static_cast<std::size_t>(nx) * ny, 0);  // 1 frontier, 2 seen
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) mark[iy * nx + ix] = is_frontier_cell(g, ix, iy);
  std::vector<Frontier> out;
  std::vector<int> stack;
  for (int start = 0; start < nx * ny; ++start) {
    if (mark[start] != 1) continue;
    Frontier f;
    mark[start] = 2;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cx = c % nx, cy = c / nx;
      f.cells.emplace_back(cx, cy);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (!g.contains(x, y) || mark[y * nx + x] != 1) continue;
          mark[y * nx + x] = 2;
          stack.push_back(y * nx + x);
        }
    }
    if (static_cast<int>(f.cells.size()) < min_cells) continue;
    for (const auto& c : f.cells) f.centroid += g.centre(c.x(), c.y());
    f.centroid /= static_cast<double>(f.cells.size());
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace comap::master::exploration
