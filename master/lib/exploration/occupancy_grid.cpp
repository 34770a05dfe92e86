#include "occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace comap::master::exploration {

void GridOptions::validate() const {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("occupancy grid: " + what);
  };
  if (!(resolution > 0.0)) fail("resolution must be > 0");
  if (!(width > 0.0) || !(height > 0.0)) fail("width and height must be > 0");
  if (width / resolution * (height / resolution) > 4e7) fail("more than 4e7 cells");
  if (!origin.allFinite()) fail("origin must be finite");
  if (!(obstacle_min_z > 0.0) || !(obstacle_max_z > obstacle_min_z))
    fail("need 0 < obstacle_min_z < obstacle_max_z");
  if (!(max_range > 0.0)) fail("max_range must be > 0");
  if (!(hit > 0.0f) || !(miss < 0.0f)) fail("hit must be > 0 and miss < 0");
  if (!(clamp_min < 0.0f) || !(clamp_max > 0.0f)) fail("need clamp_min < 0 < clamp_max");
}

OccupancyGrid::OccupancyGrid(const GridOptions& options) : options_(options) {
  options_.validate();
  nx_ = static_cast<int>(std::ceil(options_.width / options_.resolution));
  ny_ = static_cast<int>(std::ceil(options_.height / options_.resolution));
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_;
  log_odds_.assign(n, 0.0f);
  observed_.assign(n, 0);
  touched_.assign(n, 0);
  touched_hit_.assign(n, 0);
}

Eigen::Vector2i OccupancyGrid::cell_of(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = (p - options_.origin) / options_.resolution;
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

Eigen::Vector2d OccupancyGrid::centre(int ix, int iy) const {
  return options_.origin + options_.resolution * Eigen::Vector2d(ix + 0.5, iy + 0.5);
}

CellState OccupancyGrid::state_at(int i) const {
  if (!observed_[i]) return CellState::unknown;
  return log_odds_[i] > 0.0f ? CellState::occupied : CellState::free;
}

void OccupancyGrid::set(int ix, int iy, CellState state) {
  const int i = index(ix, iy);
  const std::uint8_t observed = state != CellState::unknown;
  const float v = state == CellState::occupied ? options_.clamp_max
                  : state == CellState::free   ? options_.clamp_min
                                               : 0.0f;
  if (observed_[i] == observed && log_odds_[i] == v) return;
  observed_[i] = observed;
  log_odds_[i] = v;
  ++version_;
}

std::size_t OccupancyGrid::count(CellState state) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < log_odds_.size(); ++i) n += state_at(static_cast<int>(i)) == state;
  return n;
}

template <typename Visit>
void OccupancyGrid::walk(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Visit&& visit) const {
  const double res = options_.resolution;
  const Eigen::Vector2d pa = (a - options_.origin) / res, pb = (b - options_.origin) / res;
  Eigen::Vector2i c(static_cast<int>(std::floor(pa.x())), static_cast<int>(std::floor(pa.y())));
  const Eigen::Vector2i end(static_cast<int>(std::floor(pb.x())),
                            static_cast<int>(std::floor(pb.y())));
  const Eigen::Vector2d d = pb - pa;
  int step[2];
  double t_max[2], t_delta[2];
  for (int k = 0; k < 2; ++k) {
    if (d[k] > 0) {
      step[k] = 1;
      t_max[k] = (c[k] + 1 - pa[k]) / d[k];
      t_delta[k] = 1.0 / d[k];
    } else if (d[k] < 0) {
      step[k] = -1;
      t_max[k] = (c[k] - pa[k]) / d[k];
      t_delta[k] = -1.0 / d[k];
    } else {
      step[k] = 0;
      t_max[k] = std::numeric_limits<double>::infinity();
      t_delta[k] = std::numeric_limits<double>::infinity();
    }
  }
  const int max_steps = std::abs(end.x() - c.x()) + std::abs(end.y() - c.y()) + 1;
  for (int s = 0; s < max_steps; ++s) {
    if (!visit(c)) return;
    if (c == end) return;
    const int k = t_max[0] < t_max[1] ? 0 : 1;
    c[k] += step[k];
    t_max[k] += t_delta[k];
  }
}

void OccupancyGrid::integrate(const Eigen::Vector3d& o,
                              const std::vector<Eigen::Vector3f>& points) {
  if (++scan_number_ == 0) {  // wrapped: forget the old marks
    std::fill(touched_.begin(), touched_.end(), 0u);
    scan_number_ = 1;
  }
  const double z_lo = options_.floor_z + options_.obstacle_min_z;
  const double z_hi = options_.floor_z + options_.obstacle_max_z;
  std::vector<int> cells;  // the cells this scan touched
  const auto touch = [&](const Eigen::Vector2i& c, bool hit) {
    if (!contains(c.x(), c.y())) return;
    const int i = index(c.x(), c.y());
    if (touched_[i] != scan_number_) {
      touched_[i] = scan_number_;
      touched_hit_[i] = hit;
      cells.push_back(i);
    } else if (hit) {
      touched_hit_[i] = 1;
    }
  };
  for (const Eigen::Vector3f& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (!p.allFinite()) continue;
    const Eigen::Vector3d d = p - o;
    if (d.norm() > options_.max_range) continue;
    // The part of the ray inside the band: t in [t0, t1] of o + t d.
    double t0 = 0.0, t1 = 1.0;
    if (std::abs(d.z()) < 1e-12) {
      if (o.z() < z_lo || o.z() > z_hi) t1 = -1.0;
    } else {
      double ta = (z_lo - o.z()) / d.z(), tb = (z_hi - o.z()) / d.z();
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    const bool in_band = p.z() >= z_lo && p.z() <= z_hi;
    const Eigen::Vector2i end_cell = cell_of(p.head<2>());
    if (t1 > t0) {
      const Eigen::Vector2d a = (o + t0 * d).head<2>(), b = (o + t1 * d).head<2>();
      walk(a, b, [&](const Eigen::Vector2i& c) {
        if (in_band && c == end_cell) return false;
        touch(c, false);
        return true;
      });
    }
    if (in_band)
      touch(end_cell, true);
    else if (p.z() < z_lo)
      touch(end_cell, false);
  }
  if (!cells.empty()) ++version_;
  for (const int i : cells) {
    observed_[i] = 1;
    const float v = log_odds_[i] + (touched_hit_[i] ? options_.hit : options_.miss);
    log_odds_[i] = std::clamp(v, options_.clamp_min, options_.clamp_max);
  }
}

}  // namespace comap::master::exploration
