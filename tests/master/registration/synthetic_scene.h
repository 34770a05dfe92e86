#pragma once
// Seeded synthetic scenes for the registration tests and benchmarks: surfaces sampled
// uniformly by area with Gaussian noise, in the world frame.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <vector>

namespace comap::master::registration::testing {

// A rectangle corner + s * u + t * v, s, t in [0, 1].
struct Patch {
  Eigen::Vector3d corner, u, v;
  double area() const { return u.cross(v).norm(); }
};

inline void add_box(std::vector<Patch>& patches, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& size) {
  const Eigen::Vector3d x(size.x(), 0, 0), y(0, size.y(), 0), z(0, 0, size.z());
  patches.push_back({lo + z, x, y});  // top
  patches.push_back({lo, x, z});      // -y side
  patches.push_back({lo + y, x, z});  // +y side
  patches.push_back({lo, y, z});      // -x side
  patches.push_back({lo + x, y, z});  // +x side
}

// A 6 x 5 x 2.5 m room (floor, four walls, no ceiling) with three boxes of different sizes.
inline std::vector<Patch> room_patches() {
  std::vector<Patch> p;
  const double L = 6.0, W = 5.0, H = 2.5;
  p.push_back({{0, 0, 0}, {L, 0, 0}, {0, W, 0}});  // floor
  p.push_back({{0, 0, 0}, {L, 0, 0}, {0, 0, H}});  // wall y = 0
  p.push_back({{0, W, 0}, {L, 0, 0}, {0, 0, H}});  // wall y = W
  p.push_back({{0, 0, 0}, {0, W, 0}, {0, 0, H}});  // wall x = 0
  p.push_back({{L, 0, 0}, {0, W, 0}, {0, 0, H}});  // wall x = L
  add_box(p, {1.0, 1.0, 0.0}, {0.8, 0.6, 1.0});
  add_box(p, {4.0, 3.0, 0.0}, {1.2, 0.5, 0.7});
  add_box(p, {2.5, 3.8, 0.0}, {0.5, 0.5, 1.6});
  return p;
}

// A featureless corridor, 20 m long along x, 2 m wide, 2.5 m high (floor, walls, ceiling).
inline std::vector<Patch> corridor_patches() {
  const double L = 20.0, W = 2.0, H = 2.5;
  return {{{0, 0, 0}, {L, 0, 0}, {0, W, 0}},
          {{0, 0, H}, {L, 0, 0}, {0, W, 0}},
          {{0, 0, 0}, {L, 0, 0}, {0, 0, H}},
          {{0, W, 0}, {L, 0, 0}, {0, 0, H}}};
}

// `count` points on the patches, uniformly by area, with isotropic noise of `noise` m.
inline std::vector<Eigen::Vector3f> sample_patches(const std::vector<Patch>& patches, int count,
                                                   double noise, std::mt19937& rng) {
  std::vector<double> areas;
  for (const Patch& p : patches) areas.push_back(p.area());
  std::discrete_distribution<int> pick(areas.begin(), areas.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<Eigen::Vector3f> points;
  points.reserve(count);
  for (int i = 0; i < count; ++i) {
    const Patch& p = patches[pick(rng)];
    const Eigen::Vector3d q = p.corner + unit(rng) * p.u + unit(rng) * p.v +
                              Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    points.push_back(q.cast<float>());
  }
  return points;
}

// Replaces `fraction` of the points by points uniform in the box [lo, hi].
inline void add_outliers(std::vector<Eigen::Vector3f>& points, double fraction,
                         const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t n = static_cast<std::size_t>(fraction * points.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(unit(rng) * points.size()) % points.size();
    const Eigen::Vector3d u(unit(rng), unit(rng), unit(rng));
    points[k] = (lo + u.cwiseProduct(hi - lo)).cast<float>();
  }
}

// The points seen from the source frame: p_source = T_world_source^-1 p_world.
inline std::vector<Eigen::Vector3f> to_source_frame(const std::vector<Eigen::Vector3f>& world,
                                                    const Eigen::Isometry3d& T_world_source) {
  const Eigen::Isometry3f T = T_world_source.inverse().cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(world.size());
  for (const Eigen::Vector3f& p : world) out.push_back(T * p);
  return out;
}

inline Eigen::Isometry3d pose_from(double x, double y, double z, double roll_deg, double pitch_deg,
                                   double yaw_deg) {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Translation (m) and rotation (deg) between two poses.
inline double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
inline double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

}  // namespace comap::master::registration::testing
