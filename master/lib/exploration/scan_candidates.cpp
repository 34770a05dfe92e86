#include "scan_candidates.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "frontiers.h"

namespace comap::master::exploration {

void CandidateOptions::validate() const {
  const auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("scan candidates: ") + what);
  };
  if (!(spacing > 0.0)) fail("spacing must be > 0");
  if (!(frontier_reach > 0.0)) fail("frontier_reach must be > 0");
  if (headings < 1) fail("headings must be >= 1");
  if (!(fan_degrees > 0.0 && fan_degrees <= 360.0)) fail("fan_degrees must be in (0, 360]");
  if (!(fan_margin_degrees >= 0.0 && 2.0 * fan_margin_degrees < fan_degrees))
    fail("fan_margin_degrees must be >= 0 and leave a fan");
  if (!(gain_range > 0.0)) fail("gain_range must be > 0");
  if (!(ray_step_degrees > 0.0)) fail("ray_step_degrees must be > 0");
  if (min_gain_cells < 1) fail("min_gain_cells must be >= 1");
}

namespace scan_candidates_detail {

bool occupied(const OccupancyGrid& g, int i) { return g.state_at(i) == CellState::occupied; }

// The unknown cells along rays from `from` at angles a0, a0 + step, ..., each ray into its
// own list (so headings can share one sweep).
std::vector<std::vector<int>> sweep(const OccupancyGrid& g, const HiddenCells& hidden,
                                    const Eigen::Vector2d& from, int rays, double a0, double step,
                                    double range) {
  std::vector<std::vector<int>> out(rays);
  const double res = g.options().resolution;
  const int samples = static_cast<int>(std::ceil(range / (0.5 * res)));
  const int nx = g.nx();
  for (int r = 0; r < rays; ++r) {
    const double a = a0 + r * step;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    Eigen::Vector2i last_cell = g.cell_of(from);
    int last =
        g.contains(last_cell.x(), last_cell.y()) ? g.index(last_cell.x(), last_cell.y()) : -1;
    for (int s = 1; s <= samples; ++s) {
      const Eigen::Vector2i c = g.cell_of(from + dir * (s * 0.5 * res));
      if (!g.contains(c.x(), c.y())) break;
      const int i = g.index(c.x(), c.y());
      if (i == last) continue;
      // A diagonal step passes the corner of its two side cells: either one closes it.
      if (last >= 0 && c.x() != last_cell.x() && c.y() != last_cell.y() &&
          (occupied(g, last_cell.y() * nx + c.x()) || occupied(g, c.y() * nx + last_cell.x())))
        break;
      last = i;
      last_cell = c;
      const CellState st = g.state_at(i);
      if (st == CellState::occupied) break;
      if (st == CellState::unknown && (hidden.empty() || !hidden[i])) out[r].push_back(i);
    }
  }
  return out;
}

}  // namespace scan_candidates_detail

std::vector<int> visible_unknown(const OccupancyGrid& g, const geometry::Pose2& pose,
                                 const CandidateOptions& o, const HiddenCells& hidden) {
  using namespace scan_candidates_detail;
  // The same rays as candidates_at: every ray_step from angle 0, the fan_rays nearest the yaw.
  const double step = o.ray_step_degrees * geometry::kDeg;
  const int rays = std::max(1, static_cast<int>(std::lround(360.0 / o.ray_step_degrees)));
  const int fan_rays =
      std::min(rays, static_cast<int>(std::floor(o.gain_fan_degrees() / o.ray_step_degrees)) + 1);
  const int centre_ray = static_cast<int>(std::lround(geometry::wrap_angle(pose.yaw) / step));
  std::vector<int> cells;
  for (int k = 0; k < fan_rays; ++k) {
    // Ray r at exactly the angle r * step that candidates_at's sweep from 0 gives it.
    const int r = ((centre_ray - fan_rays / 2 + k) % rays + rays) % rays;
    for (const auto& ray : sweep(g, hidden, {pose.x, pose.y}, 1, r * step, step,
                                 std::min(o.gain_range, g.options().max_range)))
      cells.insert(cells.end(), ray.begin(), ray.end());
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

std::size_t mark_hidden(const OccupancyGrid& g, const geometry::Pose2& pose,
                        const CandidateOptions& o, HiddenCells& hidden) {
  if (hidden.size() != static_cast<std::size_t>(g.nx()) * g.ny())
    hidden.assign(static_cast<std::size_t>(g.nx()) * g.ny(), 0);
  std::size_t n = 0;
  for (const int i : visible_unknown(g, pose, o, hidden)) {
    n += hidden[i] == 0;
    hidden[i] = 1;
  }
  return n;
}

std::vector<Eigen::Vector2i> candidate_positions(const OccupancyGrid& g, const CostGrid& costs,
                                                 const CandidateOptions& o) {
  o.validate();
  const double res = g.options().resolution;
  const int nx = g.nx(), ny = g.ny();
  // Cells within frontier_reach of a frontier cell: a dilation by the reach (square, cheap;
  // the exact disc is not needed for a candidate list).
  const int reach = static_cast<int>(std::ceil(o.frontier_reach / res));
  std::vector<std::uint8_t> near(static_cast<std::size_t>(nx) * ny, 0);
  {
    // Row pass then column pass of a max filter over the frontier mask.
    std::vector<std::uint8_t> f(static_cast<std::size_t>(nx) * ny, 0), rows(f.size(), 0);
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) f[iy * nx + ix] = is_frontier_cell(g, ix, iy);
    for (int iy = 0; iy < ny; ++iy) {
      int last = -1000000;
      for (int ix = 0; ix < nx; ++ix) {
        if (f[iy * nx + ix]) last = ix;
        if (ix - last <= reach) rows[iy * nx + ix] = 1;
      }
      last = 1000000;
      for (int ix = nx - 1; ix >= 0; --ix) {
        if (f[iy * nx + ix]) last = ix;
        if (last - ix <= reach) rows[iy * nx + ix] = 1;
      }
    }
    for (int ix = 0; ix < nx; ++ix) {
      int last = -1000000;
      for (int iy = 0; iy < ny; ++iy) {
        if (rows[iy * nx + ix]) last = iy;
        if (iy - last <= reach) near[iy * nx + ix] = 1;
      }
      last = 1000000;
      for (int iy = ny - 1; iy >= 0; --iy) {
        if (rows[iy * nx + ix]) last = iy;
        if (last - iy <= reach) near[iy * nx + ix] = 1;
      }
    }
  }
  std::vector<Eigen::Vector2i> positions;
  const int lattice = std::max(1, static_cast<int>(std::lround(o.spacing / res)));
  for (int iy = lattice / 2; iy < ny; iy += lattice)
    for (int ix = lattice / 2; ix < nx; ix += lattice)
      if (near[iy * nx + ix] && costs.traversable(ix, iy)) positions.emplace_back(ix, iy);
  return positions;
}

std::vector<ScanCandidate> candidates_at(const OccupancyGrid& g,
                                         const std::vector<Eigen::Vector2i>& positions,
                                         const CandidateOptions& o, const HiddenCells& hidden) {
  using namespace scan_candidates_detail;
  o.validate();
  const int nx = g.nx(), ny = g.ny();
  const double step = o.ray_step_degrees * geometry::kDeg;
  const int rays = std::max(1, static_cast<int>(std::lround(360.0 / o.ray_step_degrees)));
  const int fan_rays =
      std::min(rays, static_cast<int>(std::floor(o.gain_fan_degrees() / o.ray_step_degrees)) + 1);
  std::vector<ScanCandidate> out;
  std::vector<int> seen(static_cast<std::size_t>(nx) * ny, -1);
  int stamp = 0;
  for (const auto& p : positions) {
    const Eigen::Vector2d xy = g.centre(p.x(), p.y());
    const auto all =
        sweep(g, hidden, xy, rays, 0.0, step, std::min(o.gain_range, g.options().max_range));
    for (int h = 0; h < o.headings; ++h) {
      const double yaw = geometry::wrap_angle(2.0 * geometry::kPi * h / o.headings);
      const int centre_ray = static_cast<int>(std::lround(yaw / step));
      ScanCandidate c;
      c.pose = {xy.x(), xy.y(), yaw};
      c.cell = p;
      ++stamp;
      for (int k = 0; k < fan_rays; ++k) {
        const int r = ((centre_ray - fan_rays / 2 + k) % rays + rays) % rays;
        for (const int i : all[r])
          if (seen[i] != stamp) {
            seen[i] = stamp;
            c.visible.push_back(i);
          }
      }
      if (static_cast<int>(c.visible.size()) < o.min_gain_cells) continue;
      std::sort(c.visible.begin(), c.visible.end());
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::vector<ScanCandidate> scan_candidates(const OccupancyGrid& g, const CostGrid& costs,
                                           const std::vector<Eigen::Vector2i>& robot_cells,
                                           const CandidateOptions& o, const HiddenCells& hidden) {
  std::vector<Eigen::Vector2i> positions = candidate_positions(g, costs, o);
  for (const auto& c : robot_cells)
    if (costs.traversable(c.x(), c.y()) &&
        std::find(positions.begin(), positions.end(), c) == positions.end())
      positions.push_back(c);
  return candidates_at(g, positions, o, hidden);
}

}  // namespace comap::master::exploration
