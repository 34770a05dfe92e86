#include "map_eval.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "random.h"

namespace comap::sim {

namespace {

// Map points bucketed in cubic cells of the cover radius (open addressing over cell keys).
class PointHash {
 public:
  PointHash(const std::vector<Eigen::Vector3f>& points, double cell) : cell_(cell) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
    keyed.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite()) continue;
      keyed.emplace_back(key_of(points[i].cast<double>()), static_cast<std::uint32_t>(i));
    }
    std::sort(keyed.begin(), keyed.end());
    sorted_.reserve(keyed.size());
    for (const auto& k : keyed) sorted_.push_back(points[k.second]);
    std::size_t unique = 0;
    for (std::size_t i = 0; i < keyed.size(); ++i)
      if (i == 0 || keyed[i].first != keyed[i - 1].first) ++unique;
    std::size_t capacity = 16;
    while (capacity < 2 * unique) capacity *= 2;
    mask_ = capacity - 1;
    slots_.assign(capacity, Slot{});
    for (std::size_t i = 0; i < keyed.size();) {
      std::size_t j = i;
      while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
      std::size_t s = mix64(keyed[i].first) & mask_;
      while (slots_[s].used) s = (s + 1) & mask_;
      slots_[s] =
          Slot{true, keyed[i].first, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)};
      i = j;
    }
  }

  // True when some point lies within `radius` (<= cell) of p.
  bool any_within(const Eigen::Vector3d& p, double radius) const {
    const float r2 = static_cast<float>(radius * radius);
    const Eigen::Vector3f pf = p.cast<float>();
    const Eigen::Vector3i c = cell_of(p);
    // The own cell first: a covered sample usually finds its point there.
    if (cell_has(c, pf, r2)) return true;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          if (cell_has(c + Eigen::Vector3i(dx, dy, dz), pf, r2)) return true;
        }
    return false;
  }

 private:
  struct Slot {
    bool used = false;
    std::uint64_t key = 0;
    std::uint32_t begin = 0, end = 0;
  };

  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)),
            static_cast<int>(std::floor(p.y() / cell_)),
            static_cast<int>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t pack(const Eigen::Vector3i& c) {
    const auto part = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffff; };
    return (part(c.x()) << 42) | (part(c.y()) << 21) | part(c.z());
  }
  std::uint64_t key_of(const Eigen::Vector3d& p) const { return pack(cell_of(p)); }

  bool cell_has(const Eigen::Vector3i& c, const Eigen::Vector3f& p, float r2) const {
    const std::uint64_t key = pack(c);
    for (std::size_t s = mix64(key) & mask_; slots_[s].used; s = (s + 1) & mask_) {
      if (slots_[s].key != key) continue;
      for (std::uint32_t i = slots_[s].begin; i < slots_[s].end; ++i)
        if ((sorted_[i] - p).squaredNorm() <= r2) return true;
      return false;
    }
    return false;
  }

  double cell_;
  std::vector<Eigen::Vector3f> sorted_;
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
};

// One station's cone, precomputed.
struct Cone {
  Eigen::Matrix3d R_sensor_world;
  Eigen::Vector3d origin;
  double cos_half_fan;
  double max_range;
  double rotation;  // rad
  bool full_turn;   // the rotation sweeps the whole cone

  explicit Cone(const Eigen::Isometry3d& T_world_sensor, const range::RosiModel& m)
      : R_sensor_world(T_world_sensor.linear().transpose()),
        origin(T_world_sensor.translation()),
        cos_half_fan(std::cos(m.fan_degrees * M_PI / 360.0)),
        max_range(m.max_range),
        rotation(m.rotation_degrees * M_PI / 180.0),
        full_turn(m.rotation_degrees >= 180.0 - 1e-9) {}

  // Inside the cone and range, facing the sensor; returns the distance or -1.
  double admits(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
    const Eigen::Vector3d v = p - origin;
    if (n.dot(v) >= 0.0) return -1.0;  // back face
    const double d2 = v.squaredNorm();
    if (d2 > max_range * max_range || d2 < 1e-12) return -1.0;
    const Eigen::Vector3d q = R_sensor_world * v;
    const double d = std::sqrt(d2);
    if (q.x() < cos_half_fan * d) return -1.0;
    if (!full_turn) {
      // Beam (theta, phi) and (-theta, phi + pi) are the same ray.
      const auto in_sweep = [&](double phi) {
        phi = std::fmod(phi + 4 * M_PI, 2 * M_PI);
        return phi <= rotation;
      };
      const double phi = std::atan2(q.z(), q.y());
      if (!in_sweep(phi) && !in_sweep(phi + M_PI)) return -1.0;
    }
    return d;
  }
};

bool unobstructed(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& p,
                  double distance, double tolerance) {
  const Eigen::Vector3d dir = (p - origin) / distance;
  const auto hit = world.raycast(origin, dir, distance + tolerance);
  return hit && hit->distance >= distance - tolerance;
}

double signed_distance(const World& world, const Eigen::Vector3d& p) {
  const double d = world.distance_to_surface(p);
  return world.inside_solid(p) ? -d : d;
}

// The point-to-plane offset of the map (the header's formula).
void estimate_offset(const std::vector<Eigen::Vector3f>& map_points, const World& world,
                     const MapEvalOptions& options, MapQuality& q) {
  constexpr double h = 1e-4;
  const std::size_t stride =
      std::max<std::size_t>(1, map_points.size() / std::max<std::size_t>(1, options.offset_points));
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < map_points.size(); i += stride) {
    if (!map_points[i].allFinite()) continue;
    const Eigen::Vector3d p = map_points[i].cast<double>();
    const double s = signed_distance(world, p);
    if (std::abs(s) > options.cover_radius) continue;
    Eigen::Vector3d n;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
      n[a] = (signed_distance(world, p + e) - signed_distance(world, p - e)) / (2.0 * h);
    }
    if (!(n.norm() > 0.5)) continue;  // on a ridge of the distance field: no normal
    n.normalize();
    A += n * n.transpose();
    b += s * n;
    ++q.num_offset_points;
  }
  if (q.num_offset_points < 3) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  // Each direction needs the weight of offset_min_facing points facing it.
  q.offset_valid = eig.eigenvalues().minCoeff() >= options.offset_min_facing;
  if (q.offset_valid) q.offset = A.ldlt().solve(b);
}

}  // namespace

bool station_sees(const World& world, const Eigen::Isometry3d& T_world_sensor,
                  const range::RosiModel& model, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                  double tolerance) {
  const Cone cone(T_world_sensor, model);
  const double d = cone.admits(p, n);
  return d > 0.0 && unobstructed(world, cone.origin, p, d, tolerance);
}

MapQuality evaluate_map(const std::vector<Eigen::Vector3f>& map_points, const World& world,
                        const std::vector<Eigen::Isometry3d>& T_world_sensor_stations,
                        const range::RosiModel& model, const MapEvalOptions& options) {
  MapQuality q;

  // Accuracy.
  std::vector<double> dist;
  dist.reserve(map_points.size());
  double sum2 = 0.0;
  for (const Eigen::Vector3f& p : map_points) {
    if (!p.allFinite()) continue;
    const double d = world.distance_to_surface(p.cast<double>());
    dist.push_back(d);
    sum2 += d * d;
  }
  q.num_map_points = dist.size();
  if (!dist.empty()) {
    q.rms = std::sqrt(sum2 / static_cast<double>(dist.size()));
    q.max = *std::max_element(dist.begin(), dist.end());
    const std::size_t k =
        std::min(dist.size() - 1,
                 static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(dist.size()))) - 1);
    std::nth_element(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(k), dist.end());
    q.p95 = dist[k];
    q.wall_thickness_p95 = 2.0 * q.p95;
  }
  estimate_offset(map_points, world, options, q);

  // Completeness.
  const PointHash hash(map_points, options.cover_radius);
  std::vector<Cone> cones;
  for (const Eigen::Isometry3d& T : T_world_sensor_stations) cones.emplace_back(T, model);
  std::size_t last_seen = 0;  // consecutive samples are usually seen by the same station
  world.for_each_surface_sample(options.sample_spacing, [&](const SurfacePoint& s) {
    ++q.num_samples;
    const Eigen::Vector3d p = s.position.cast<double>();
    const Eigen::Vector3d n = s.normal.cast<double>();
    const bool covered = !map_points.empty() && hash.any_within(p, options.cover_radius);
    bool visible = false;
    for (std::size_t k = 0; k < cones.size() && !visible; ++k) {
      const std::size_t c = (last_seen + k) % cones.size();
      const double d = cones[c].admits(p, n);
      if (d > 0.0 && unobstructed(world, cones[c].origin, p, d, options.visibility_tolerance)) {
        visible = true;
        last_seen = c;
      }
    }
    if (covered) ++q.num_covered;
    if (visible) {
      ++q.num_visible;
      if (covered) ++q.num_covered_visible;
    }
  });
  if (q.num_visible > 0)
    q.completeness_visible =
        static_cast<double>(q.num_covered_visible) / static_cast<double>(q.num_visible);
  if (q.num_samples > 0)
    q.completeness_world = static_cast<double>(q.num_covered) / static_cast<double>(q.num_samples);
  return q;
}

}  // namespace comap::sim
