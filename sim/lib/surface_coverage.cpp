#include "surface_coverage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry/pose.h"
#include "rosi_simulator.h"
#include "simulated_drive.h"

namespace comap::sim {

void CoverageOptions::validate() const {
  if (!(spacing > 0.0)) throw std::invalid_argument("coverage: spacing must be > 0");
  if (!(cover_radius > 0.0)) throw std::invalid_argument("coverage: cover_radius must be > 0");
}

SurfaceCoverage::SurfaceCoverage(const World& world, const CoverageOptions& options)
    : options_(options) {
  options_.validate();
  world.for_each_surface_sample(options_.spacing,
                                [&](const SurfacePoint& s) { samples_.push_back(s.position); });
  Eigen::Vector3f mn = Eigen::Vector3f::Constant(1e30f), mx = Eigen::Vector3f::Constant(-1e30f);
  for (const auto& p : samples_) {
    mn = mn.cwiseMin(p);
    mx = mx.cwiseMax(p);
  }
  if (samples_.empty()) mn = mx = Eigen::Vector3f::Zero();
  const double c = options_.cover_radius;
  lo_ = mn.cast<double>() - Eigen::Vector3d::Constant(c);
  for (int k = 0; k < 3; ++k) dims_[k] = static_cast<int>(std::ceil((mx[k] - lo_[k] + c) / c)) + 1;
  const std::size_t cells = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  std::vector<std::uint32_t> cell_of(samples_.size());
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const Eigen::Vector3i q = ((samples_[i].cast<double>() - lo_) / c).array().floor().cast<int>().matrix();
    cell_of[i] = static_cast<std::uint32_t>((q.z() * dims_.y() + q.y()) * dims_.x() + q.x());
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t k = 0; k < cells; ++k) cell_start_[k + 1] += cell_start_[k];
  cell_items_.resize(samples_.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < samples_.size(); ++i)
    cell_items_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  covered_.assign(samples_.size(), 0);
  reference_.assign(samples_.size(), 0);
}

template <typename Mark>
void SurfaceCoverage::for_each_near(const std::vector<Eigen::Vector3f>& points, Mark&& mark) {
  const double c = options_.cover_radius;
  const float r2 = static_cast<float>(c * c);
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = (p.cast<double>() - lo_) / c;
    const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y())),
              cz = static_cast<int>(std::floor(q.z()));
    for (int z = cz - 1; z <= cz + 1; ++z) {
      if (z < 0 || z >= dims_.z()) continue;
      for (int y = cy - 1; y <= cy + 1; ++y) {
        if (y < 0 || y >= dims_.y()) continue;
        for (int x = cx - 1; x <= cx + 1; ++x) {
          if (x < 0 || x >= dims_.x()) continue;
          const std::size_t cell = (static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x;
          for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
            const std::uint32_t i = cell_items_[k];
            if ((samples_[i] - p).squaredNorm() <= r2) mark(i);
          }
        }
      }
    }
  }
}

std::size_t SurfaceCoverage::cover(const std::vector<Eigen::Vector3f>& points) {
  std::size_t fresh = 0;
  for_each_near(points, [&](std::uint32_t i) {
    if (covered_[i]) return;
    covered_[i] = 1;
    ++fresh;
    ++num_covered_;
    if (!reference_[i]) ++num_union_;
  });
  return fresh;
}

void SurfaceCoverage::add_reference(const std::vector<Eigen::Vector3f>& points) {
  for_each_near(points, [&](std::uint32_t i) {
    if (reference_[i]) return;
    reference_[i] = 1;
    ++num_reference_;
    if (!covered_[i]) ++num_union_;
  });
}

double SurfaceCoverage::completeness() const {
  return num_union_ == 0 ? 0.0 : static_cast<double>(num_covered_) / num_union_;
}

void SurfaceCoverage::reset_covered() {
  std::fill(covered_.begin(), covered_.end(), 0);
  num_covered_ = 0;
  num_union_ = num_reference_;
}

std::vector<Eigen::Isometry3d> reference_stations(const World& world, const Eigen::Vector2d& start,
                                                  double robot_radius, double spacing, int headings,
                                                  const Eigen::Isometry3d& T_robot_sensor) {
  if (!(spacing > 0.0) || headings < 1)
    throw std::invalid_argument("reference_stations: spacing must be > 0 and headings >= 1");
  constexpr double kCell = 0.1;
  const auto& lo = world.spec().footprint_min;
  const auto& hi = world.spec().footprint_max;
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / kCell));
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / kCell));
  std::vector<std::int8_t> state(static_cast<std::size_t>(nx) * ny, -1);  // -1 untested
  const auto free_at = [&](int ix, int iy) {
    std::int8_t& s = state[iy * nx + ix];
    if (s < 0)
      s = !body_collides(world, lo.x() + (ix + 0.5) * kCell, lo.y() + (iy + 0.5) * kCell,
                         robot_radius, 0.1, 1.0);
    return s == 1;
  };
  std::vector<std::uint8_t> reached(state.size(), 0);
  const int sx = static_cast<int>((start.x() - lo.x()) / kCell),
            sy = static_cast<int>((start.y() - lo.y()) / kCell);
  std::vector<int> stack;
  if (sx >= 0 && sy >= 0 && sx < nx && sy < ny && free_at(sx, sy)) {
    reached[sy * nx + sx] = 1;
    stack.push_back(sy * nx + sx);
  }
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const int cx = c % nx, cy = c / nx;
    constexpr int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int x = cx + dx[k], y = cy + dy[k];
      if (x < 0 || y < 0 || x >= nx || y >= ny || reached[y * nx + x] || !free_at(x, y)) continue;
      reached[y * nx + x] = 1;
      stack.push_back(y * nx + x);
    }
  }
  std::vector<Eigen::Isometry3d> out;
  const int step = std::max(1, static_cast<int>(std::lround(spacing / kCell)));
  for (int iy = step / 2; iy < ny; iy += step)
    for (int ix = step / 2; ix < nx; ix += step) {
      if (!reached[iy * nx + ix]) continue;
      for (int h = 0; h < headings; ++h) {
        const double yaw = 2.0 * geometry::kPi * h / headings;
        out.push_back(geometry::planar_pose(lo.x() + (ix + 0.5) * kCell,
                                            lo.y() + (iy + 0.5) * kCell, world.spec().floor.height,
                                            yaw) *
                      T_robot_sensor);
      }
    }
  return out;
}

void survey_reference(SurfaceCoverage& coverage, const World& world,
                      const std::vector<Eigen::Isometry3d>& stations,
                      const range::RosiModel& model) {
  range::RosiModel exact = model;
  exact.range_noise = 0.0;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const auto image = simulate_scan(world, exact, stations[i], ScanNoise::none(), i + 1);
    auto points = range::to_points(image);
    for (auto& p : points) p = (stations[i] * p.cast<double>()).cast<float>();
    coverage.add_reference(points);
  }
}

}  // namespace comap::sim
