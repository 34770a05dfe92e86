#pragma once
// The master's 2D occupancy grid of the floor, fed by fused scan points and their sensor
// origins: what the exploration planner knows of where a robot may drive.
//
// A robot is an obstacle-height band above the floor [floor_z + obstacle_min_z,
// floor_z + obstacle_max_z]; the floor is flat. Each return p seen from origin o:
//   - the part of the ray o->p inside the band clears the cells it crosses (a miss), except
//     the cell of p itself when p ends inside the band;
//   - p inside the band marks its cell occupied (a hit);
//   - p on the floor (z < floor_z + obstacle_min_z) clears its cell; p above the band
//     (ceiling, a wall's upper part) marks nothing: it says nothing about the band there.
// So a ray to the ceiling over a desk never clears the desk, while the rays that hit the
// desk's side in the band mark it. Per scan, each cell takes at most one update and a hit
// beats a miss (OctoMap's per-scan discretisation, Hornung et al. 2013, Sec. III-C); the
// log-odds add up across scans and are clamped (Sec. III-B), so later scans can undo
// an earlier one. A cell is unknown until some scan updated it, occupied when its log-odds
// are > 0, else free.
//
// Why not OctoMap: the planner needs the floor's traversability only, and a flat 2D grid with
// the band rule is a few hundred lines, exact on cell boundaries (Amanatides-Woo traversal)
// and cheap to copy for frontier and visibility queries.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace comap::master::exploration {

enum class CellState : std::uint8_t { unknown, free, occupied };

struct GridOptions {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // min corner of the area of operation
  double width = 20.0, height = 20.0;                // metres along x and y
  double resolution = 0.1;                           // cell side, metres
  double floor_z = 0.0;
  double obstacle_min_z = 0.08;     // above the floor: lower is floor (range noise, carpet)
  double obstacle_max_z = 1.2;      // above the floor: the robot's height with its scanner
  double max_range = 8.0;           // returns farther than this are ignored
  float hit = 0.85f, miss = -0.4f;  // log-odds increments
  float clamp_min = -2.0f, clamp_max = 3.5f;

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

class OccupancyGrid {
 public:
  explicit OccupancyGrid(const GridOptions& options);

  const GridOptions& options() const { return options_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_; }
  int index(int ix, int iy) const { return iy * nx_ + ix; }
  // The cell holding world point (x, y) (may be outside the grid: check contains()).
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre(int ix, int iy) const;

  CellState state(int ix, int iy) const { return state_at(index(ix, iy)); }
  CellState state_at(int i) const;
  float log_odds(int ix, int iy) const { return log_odds_[index(ix, iy)]; }

  // One scan: points in the world frame seen from sensor_origin (world frame).
  void integrate(const Eigen::Vector3d& sensor_origin, const std::vector<Eigen::Vector3f>& points);
  // Sets one cell (hand-made grids in tests, a prior map).
  void set(int ix, int iy, CellState state);

  std::size_t count(CellState state) const;
  // Changes whenever some cell's log-odds changed (a scan, set()): what was computed from the
  // grid at one version holds while the version stays.
  std::uint64_t version() const { return version_; }

 private:
  // The cells the segment a -> b (world xy) crosses, in order (Amanatides-Woo).
  template <typename Visit>
  void walk(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Visit&& visit) const;

  GridOptions options_;
  int nx_ = 0, ny_ = 0;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> observed_;
  // Per-scan discretisation: the scan number that last touched a cell, and how.
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint8_t> touched_hit_;
  std::uint32_t scan_number_ = 0;
  std::uint64_t version_ = 0;
};

}  // namespace comap::master::exploration
