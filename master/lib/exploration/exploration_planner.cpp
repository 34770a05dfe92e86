#include "exploration_planner.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

namespace comap::master::exploration {

void ExplorationOptions::validate() const {
  grid.validate();
  traversability.validate();
  candidates.validate();
  allocation.validate();
  const auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("exploration: ") + what);
  };
  if (!(waypoint_spacing > 0.0)) fail("waypoint_spacing must be > 0");
  if (!(timeout_factor >= 1.0)) fail("timeout_factor must be >= 1");
  if (!(timeout_slack >= 0.0)) fail("timeout_slack must be >= 0");
  if (max_target_failures < 1) fail("max_target_failures must be >= 1");
  if (!(failure_radius > 0.0)) fail("failure_radius must be > 0");
  if (!(footprint_radius >= 0.0)) fail("footprint_radius must be >= 0");
}

ExplorationPlanner::ExplorationPlanner(const ExplorationOptions& options,
                                       std::vector<std::string> robot_ids)
    : options_(options), grid_((options.validate(), options.grid)) {
  if (robot_ids.empty()) throw std::invalid_argument("exploration: no robots");
  for (auto& id : robot_ids) {
    Robot r;
    r.id = std::move(id);
    robots_.push_back(std::move(r));
  }
}

void ExplorationPlanner::mark_footprint(const geometry::Pose2& pose) {
  const double res = grid_.options().resolution;
  const int k = static_cast<int>(std::ceil(options_.footprint_radius / res));
  const Eigen::Vector2i c = grid_.cell_of({pose.x, pose.y});
  for (int dy = -k; dy <= k; ++dy)
    for (int dx = -k; dx <= k; ++dx) {
      const int x = c.x() + dx, y = c.y() + dy;
      if (!grid_.contains(x, y) || grid_.state(x, y) != CellState::unknown) continue;
      if ((grid_.centre(x, y) - Eigen::Vector2d(pose.x, pose.y)).norm() > options_.footprint_radius)
        continue;
      grid_.set(x, y, CellState::free);
    }
}

void ExplorationPlanner::report_pose(int robot, const geometry::Pose2& estimate, double) {
  Robot& r = robots_.at(robot);
  r.estimate = estimate;
  r.lost = false;
  mark_footprint(estimate);
}

void ExplorationPlanner::report_scanning(int robot, double) {
  Robot& r = robots_.at(robot);
  r.lost = false;
  r.scanning = r.task.has_value();
}

void ExplorationPlanner::add_scan(int robot, const geometry::Pose2& estimate,
                                  const Eigen::Vector3d& sensor_origin,
                                  const std::vector<Eigen::Vector3f>& points, double now) {
  grid_.integrate(sensor_origin, points);
  Robot& r = robots_.at(robot);
  // What the scan was sent for and did not deliver is hidden from now on (from the target's
  // pose: the very prediction the planner would make again).
  const geometry::Pose2 view = r.task ? r.task->target : estimate;
  if (mark_hidden(grid_, view, options_.candidates, hidden_) > 0) ++hidden_version_;
  report_pose(robot, estimate, now);
  r.task.reset();
  r.scanning = false;
}

void ExplorationPlanner::report_failure(int robot, std::uint64_t task_id, double,
                                        const std::optional<Eigen::Vector2d>& contact) {
  Robot& r = robots_.at(robot);
  if (contact && contact->allFinite()) {
    const Eigen::Vector2i c = grid_.cell_of(*contact);
    if (grid_.contains(c.x(), c.y())) grid_.set(c.x(), c.y(), CellState::occupied);
  }
  if (!r.task || r.task->id != task_id) return;  // an old task: already replaced
  const Eigen::Vector2d at(r.task->target.x, r.task->target.y);
  bool counted = false;
  for (auto& f : failed_)
    if ((f.centre - at).norm() < options_.failure_radius) {
      ++f.failures;
      counted = true;
      break;
    }
  if (!counted) failed_.push_back({at, 1});
  r.task.reset();
  r.scanning = false;
}

std::vector<int> ExplorationPlanner::expire(double now) {
  std::vector<int> out;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    if (!r.task || now <= r.task->deadline) continue;
    r.task.reset();
    r.scanning = false;
    r.lost = true;
    out.push_back(static_cast<int>(i));
  }
  return out;
}

bool ExplorationPlanner::given_up(const geometry::Pose2& pose) const {
  for (const auto& f : failed_)
    if (f.failures >= options_.max_target_failures &&
        (f.centre - Eigen::Vector2d(pose.x, pose.y)).norm() < options_.failure_radius)
      return true;
  return false;
}

bool ExplorationPlanner::finished() const {
  if (!planned_) return false;
  for (const auto& r : robots_)
    if (r.task) return false;
  return last_candidates_ == 0;
}

void ExplorationPlanner::check_no_overlap() const {
  for (std::size_t a = 0; a < robots_.size(); ++a)
    for (std::size_t b = a + 1; b < robots_.size(); ++b) {
      if (!robots_[a].task || !robots_[b].task) continue;
      if (targets_overlap(robots_[a].task->target, robots_[b].task->target,
                          options_.allocation.min_separation))
        throw std::logic_error("exploration: the targets of " + robots_[a].id + " and " +
                               robots_[b].id + " overlap");
    }
}

std::vector<Task> ExplorationPlanner::plan(double now) {
  planned_ = true;
  const double res = grid_.options().resolution;
  if (!cache_.valid || cache_.version != grid_.version() ||
      cache_.hidden_version != hidden_version_) {
    cache_.costs = traversability(grid_, options_.traversability);
    cache_.positions = candidate_positions(grid_, cache_.costs, options_.candidates);
    cache_.candidates = candidates_at(grid_, cache_.positions, options_.candidates, hidden_);
    cache_.fields.clear();
    cache_.version = grid_.version();
    cache_.hidden_version = hidden_version_;
    cache_.valid = true;
    ++full_plans_;
  }
  const CostGrid& costs = cache_.costs;
  // The robots that may take part: reported, not lost.
  std::vector<int> active;
  std::vector<Eigen::Vector2i> cells;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Robot& r = robots_[i];
    if (!r.estimate || r.lost) continue;
    const auto c = nearest_traversable(costs, grid_.cell_of({r.estimate->x, r.estimate->y}),
                                       static_cast<int>(std::ceil(0.6 / res)));
    if (!c) continue;  // boxed in: waits for the next scan to free it
    active.push_back(static_cast<int>(i));
    cells.push_back(*c);
  }
  std::vector<ScanCandidate> candidates = cache_.candidates;
  {
    std::vector<Eigen::Vector2i> extra;  // robot cells off the lattice: a robot may scan there
    for (const auto& c : cells)
      if (std::find(cache_.positions.begin(), cache_.positions.end(), c) ==
              cache_.positions.end() &&
          std::find(extra.begin(), extra.end(), c) == extra.end())
        extra.push_back(c);
    auto more = candidates_at(grid_, extra, options_.candidates, hidden_);
    candidates.insert(candidates.end(), std::make_move_iterator(more.begin()),
                      std::make_move_iterator(more.end()));
  }
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                  [&](const ScanCandidate& c) { return given_up(c.pose); }),
                   candidates.end());
  // Each robot's cost field (the cached one for its start cell, else Dijkstra).
  if (cache_.fields.size() > 64) cache_.fields.clear();
  std::vector<std::vector<double>> fields;
  fields.reserve(active.size());
  for (const auto& c : cells) {
    const int key = grid_.index(c.x(), c.y());
    auto it = std::find_if(cache_.fields.begin(), cache_.fields.end(),
                           [&](const auto& f) { return f.first == key; });
    if (it == cache_.fields.end()) {
      cache_.fields.emplace_back(key, cost_field(costs, c, res));
      it = std::prev(cache_.fields.end());
    }
    fields.push_back(it->second);
  }
  // Drop the candidates nobody can reach.
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                  [&](const ScanCandidate& c) {
                                    const int i = grid_.index(c.cell.x(), c.cell.y());
                                    for (const auto& f : fields)
                                      if (std::isfinite(f[i])) return false;
                                    return true;
                                  }),
                   candidates.end());
  last_candidates_ = candidates.size();

  const auto same_pose = [](const geometry::Pose2& a, const geometry::Pose2& b) {
    return std::hypot(a.x - b.x, a.y - b.y) < 1e-6 &&
           std::abs(geometry::wrap_angle(a.yaw - b.yaw)) < 1e-6;
  };
  // Who is re-allocated, who keeps a fixed target.
  std::vector<int> movers;  // indices into active
  std::vector<geometry::Pose2> fixed;
  std::vector<int> fixed_cells;
  const int min_gain = options_.allocation.min_gain_cells;
  for (std::size_t k = 0; k < active.size(); ++k) {
    Robot& r = robots_[active[k]];
    bool keep = r.task && r.scanning;
    if (!keep && r.task && options_.allocator == Allocator::greedy) {
      const auto still = visible_unknown(grid_, r.task->target, options_.candidates, hidden_);
      keep = static_cast<int>(still.size()) >= min_gain && !given_up(r.task->target);
    }
    if (keep) {
      fixed.push_back(r.task->target);
      const auto v = visible_unknown(grid_, r.task->target, options_.candidates, hidden_);
      fixed_cells.insert(fixed_cells.end(), v.begin(), v.end());
    } else {
      movers.push_back(static_cast<int>(k));
    }
  }
  // Robots that hold a task but are not active (boxed in) keep it as fixed as well.
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (!robots_[i].task) continue;
    if (std::find(active.begin(), active.end(), static_cast<int>(i)) == active.end())
      fixed.push_back(robots_[i].task->target);
  }
  std::vector<AllocationRobot> bidders;
  for (const int k : movers) {
    AllocationRobot b;
    b.cost = &fields[k];
    const Robot& r = robots_[active[k]];
    if (r.task)
      for (std::size_t c = 0; c < candidates.size(); ++c)
        if (same_pose(candidates[c].pose, r.task->target)) b.current = static_cast<int>(c);
    bidders.push_back(b);
  }
  AllocationOptions alloc = options_.allocation;
  alloc.cell_area = res * res;
  const std::vector<int> choice =
      allocate(options_.allocator, candidates, grid_.nx(), bidders, fixed, fixed_cells, alloc);

  std::vector<Task> issued;
  for (std::size_t m = 0; m < movers.size(); ++m) {
    const int k = movers[m];
    Robot& r = robots_[active[k]];
    if (choice[m] < 0) {
      r.task.reset();
      continue;
    }
    const ScanCandidate& c = candidates[choice[m]];
    if (r.task && same_pose(r.task->target, c.pose)) continue;  // keeps its task
    const auto path = astar(costs, cells[k], c.cell, res);
    if (!path) {  // the field said reachable; a path must exist
      r.task.reset();
      continue;
    }
    Task t;
    t.id = next_task_id_++;
    t.robot = active[k];
    t.target = c.pose;
    t.expected_cells = c.visible.size();
    const int every = std::max(1, static_cast<int>(std::lround(options_.waypoint_spacing / res)));
    for (std::size_t i = 0; i < path->cells.size(); ++i) {
      if (i + 1 < path->cells.size() && (i == 0 || i % every != 0)) continue;
      t.waypoints.push_back(grid_.centre(path->cells[i].x(), path->cells[i].y()));
    }
    for (std::size_t i = 1; i < path->cells.size(); ++i)
      t.path_length += res * (path->cells[i] - path->cells[i - 1]).cast<double>().norm();
    t.issued_at = now;
    t.deadline = now + options_.timeout_factor * t.path_length / options_.allocation.speed +
                 options_.allocation.scan_seconds + options_.timeout_slack;
    r.task = t;
    r.scanning = false;
    issued.push_back(t);
  }
  check_no_overlap();
  return issued;
}

}  // namespace comap::master::exploration
