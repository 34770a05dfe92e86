#include "task_allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace comap::master::exploration {

const char* to_string(Allocator a) {
  return a == Allocator::coordinated ? "coordinated" : "greedy";
}

Allocator parse_allocator(const std::string& text) {
  if (text == "coordinated") return Allocator::coordinated;
  if (text == "greedy") return Allocator::greedy;
  throw std::invalid_argument("allocator '" + text + "': expected 'coordinated' or 'greedy'");
}

void AllocationOptions::validate() const {
  const auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("allocation: ") + what);
  };
  if (!(min_separation > 0.0)) fail("min_separation must be > 0");
  if (!(speed > 0.0)) fail("speed must be > 0");
  if (!(scan_seconds >= 0.0)) fail("scan_seconds must be >= 0");
  if (!(cell_area > 0.0)) fail("cell_area must be > 0");
  if (min_gain_cells < 1) fail("min_gain_cells must be >= 1");
  if (!(keep_bonus >= 1.0)) fail("keep_bonus must be >= 1");
}

bool targets_overlap(const geometry::Pose2& a, const geometry::Pose2& b, double min_separation) {
  return std::hypot(a.x - b.x, a.y - b.y) < min_separation;
}

std::vector<int> allocate(Allocator allocator, const std::vector<ScanCandidate>& candidates,
                          int grid_width, const std::vector<AllocationRobot>& robots,
                          const std::vector<geometry::Pose2>& fixed_targets,
                          const std::vector<int>& fixed_claimed_cells, const AllocationOptions& o) {
  o.validate();
  const std::size_t nc = candidates.size(), nr = robots.size();
  std::vector<int> result(nr, -1);
  std::vector<geometry::Pose2> taken = fixed_targets;
  const auto free_of_overlap = [&](const ScanCandidate& c) {
    for (const auto& t : taken)
      if (targets_overlap(c.pose, t, o.min_separation)) return false;
    return true;
  };
  const auto cost_of = [&](std::size_t r, std::size_t c) {
    const auto& field = *robots[r].cost;
    const int i = candidates[c].cell.y() * grid_width + candidates[c].cell.x();
    return field[static_cast<std::size_t>(i)];
  };

  if (allocator == Allocator::greedy) {
    for (std::size_t r = 0; r < nr; ++r) {
      int best = -1;
      double best_cost = std::numeric_limits<double>::infinity();
      std::size_t best_gain = 0;
      for (std::size_t c = 0; c < nc; ++c) {
        if (static_cast<int>(candidates[c].visible.size()) < o.min_gain_cells) continue;
        const double cost = cost_of(r, c);
        if (!std::isfinite(cost)) continue;
        const bool better = cost < best_cost - 1e-9 ||
                            (cost < best_cost + 1e-9 && candidates[c].visible.size() > best_gain);
        if (!better || !free_of_overlap(candidates[c])) continue;
        best = static_cast<int>(c);
        best_cost = cost;
        best_gain = candidates[c].visible.size();
      }
      result[r] = best;
      if (best >= 0) taken.push_back(candidates[best].pose);
    }
    return result;
  }

  // Coordinated: sequential auction over the unclaimed cells.
  // Claimed cells as a flag per cell index (the indices are the grid's, >= 0).
  int cells = 0;
  for (const auto& c : candidates)
    for (const int i : c.visible) cells = std::max(cells, i + 1);
  for (const int i : fixed_claimed_cells) cells = std::max(cells, i + 1);
  std::vector<std::uint8_t> claimed(static_cast<std::size_t>(cells), 0);
  for (const int i : fixed_claimed_cells)
    if (i >= 0) claimed[i] = 1;
  std::vector<std::uint8_t> assigned(nr, 0);
  std::vector<int> fresh(nc, 0);
  for (std::size_t round = 0; round < nr; ++round) {
    for (std::size_t c = 0; c < nc; ++c) {
      int n = 0;
      for (const int i : candidates[c].visible) n += claimed[i] == 0;
      fresh[c] = n;
    }
    int best_r = -1, best_c = -1;
    double best_score = 0.0;
    for (std::size_t c = 0; c < nc; ++c) {
      if (fresh[c] < o.min_gain_cells || !free_of_overlap(candidates[c])) continue;
      for (std::size_t r = 0; r < nr; ++r) {
        if (assigned[r]) continue;
        const double cost = cost_of(r, c);
        if (!std::isfinite(cost)) continue;
        double score = fresh[c] * o.cell_area / (o.scan_seconds + cost / o.speed);
        if (robots[r].current == static_cast<int>(c)) score *= o.keep_bonus;
        if (score > best_score) {
          best_score = score;
          best_r = static_cast<int>(r);
          best_c = static_cast<int>(c);
        }
      }
    }
    if (best_r < 0) break;
    assigned[best_r] = 1;
    result[best_r] = best_c;
    taken.push_back(candidates[best_c].pose);
    for (const int i : candidates[best_c].visible) claimed[i] = 1;
  }
  return result;
}

}  // namespace comap::master::exploration
