#include "map/voxel_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace comap::map {
namespace voxel_map_test {

Eigen::Isometry3d some_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(2.5, -1.25, 0.75);
  return T;
}

// World points expressed in the sensor frame of T_world_sensor.
std::vector<Eigen::Vector3f> to_sensor(const std::vector<Eigen::Vector3f>& world,
                                       const Eigen::Isometry3d& T_world_sensor) {
  const Eigen::Isometry3f T_sensor_world = T_world_sensor.inverse().cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(world.size());
  for (const auto& p : world) out.push_back(T_sensor_world * p);
  return out;
}

TEST(VoxelMap, VoxelSizeFromSensorNoise) {
  const double s = VoxelMap::voxel_size_for(0.005);
  EXPECT_GE(s, 0.03);
  EXPECT_LE(s, 0.04);
  // A centroid stays inside its voxel: half-diagonal plus averaged noise under 5 cm.
  EXPECT_LT(std::sqrt(3.0) / 2 * s + 0.005, 0.05);
  EXPECT_GE(VoxelMap::voxel_size_for(1e-5), 0.01);
  EXPECT_THROW(VoxelMap::voxel_size_for(0.0), std::invalid_argument);
  EXPECT_THROW(VoxelMap::voxel_size_for(std::nan("")), std::invalid_argument);
  EXPECT_THROW(VoxelMap(0.0), std::invalid_argument);
  EXPECT_THROW(VoxelMap(-1.0), std::invalid_argument);
}

TEST(VoxelMap, NoisyPlaneFusesWithinNoiseOverRootN) {
  const double sigma = 0.005;
  const double s = VoxelMap::voxel_size_for(sigma);
  // The plane z = z0 through the middle of a voxel layer, so its noise band (+-3 sigma)
  // stays in one layer and every centroid is an unbiased mean of its points.
  const float z0 = static_cast<float>(7.5 * s);
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma));
  std::vector<Eigen::Vector3f> world;
  for (int i = 0; i < 200000; ++i) world.emplace_back(u(rng), u(rng), z0 + noise(rng));

  const Eigen::Isometry3d T = some_pose();
  VoxelMap map(s);
  map.insert(to_sensor(world, T), T);
  EXPECT_EQ(map.points_inserted(), world.size());

  double weighted_sq = 0.0;
  std::size_t checked = 0;
  std::uint64_t hits = 0;
  for (const Voxel& v : map.voxels()) {
    hits += v.hits;
    if (v.hits < 10) continue;  // the rare tail voxels of the band's far outliers
    const double error = std::abs(map.centroid(v).z() - z0);
    // 5 sigma_mean per voxel, plus float round-off of the sensor->world round trip.
    EXPECT_LT(error, 5 * sigma / std::sqrt(double(v.hits)) + 2e-5) << "hits " << v.hits;
    weighted_sq += error * error * v.hits;
    ++checked;
  }
  EXPECT_EQ(hits, world.size());
  ASSERT_GT(checked, 3000u);  // (2 m / 3.5 cm)^2 ~ 3265 voxels in the layer
  // sqrt(n) * error is distributed like the point noise.
  EXPECT_NEAR(std::sqrt(weighted_sq / checked), sigma, 0.2 * sigma);
}

TEST(VoxelMap, CubeSurfaceHitsExactlyItsShellOfVoxels) {
  // A 10 x 10 x 10 voxel cube whose faces run through voxel centres: its surface occupies
  // the shell 10^3 - 8^3 = 488 voxels.
  const double s = 0.1;
  const float lo = 0.05f, hi = 0.95f;
  std::vector<Eigen::Vector3f> points;
  for (float a = lo; a <= hi + 1e-6f; a += 0.0125f)
    for (float b = lo; b <= hi + 1e-6f; b += 0.0125f)
      for (float face : {lo, hi}) {
        points.emplace_back(face, a, b);
        points.emplace_back(a, face, b);
        points.emplace_back(a, b, face);
      }
  VoxelMap map(s);
  map.insert(points, Eigen::Isometry3d::Identity());
  EXPECT_EQ(map.size(), 488u);
  const Eigen::AlignedBox3f box = map.bounds();
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3f::Constant(lo), 1e-4f)) << box.min().transpose();
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f::Constant(hi), 1e-4f)) << box.max().transpose();
}

TEST(VoxelMap, BoxQueryMatchesBruteForceInOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 50000; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  VoxelMap map(0.2);
  map.insert(points, Eigen::Isometry3d::Identity());
  const auto all = map.points();

  auto brute = [&](const Eigen::Vector3f& min, const Eigen::Vector3f& max) {
    std::vector<Eigen::Vector3f> out;
    for (const auto& p : all)
      if ((p.array() >= min.array()).all() && (p.array() <= max.array()).all()) out.push_back(p);
    return out;
  };
  // Small boxes (cell lookup), a large one (linear pass), one beyond the map, an inverted one.
  const std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> boxes = {
      {{0.1f, 0.2f, 0.3f}, {0.9f, 1.1f, 0.7f}},    {{-0.33f, -4.9f, 2.0f}, {0.41f, -4.1f, 2.6f}},
      {{-4.0f, -4.0f, -4.0f}, {4.0f, 4.0f, 3.0f}}, {{10.0f, 10.0f, 10.0f}, {11.0f, 11.0f, 11.0f}},
      {{1.0f, 1.0f, 1.0f}, {0.0f, 2.0f, 2.0f}},
  };
  for (const auto& [min, max] : boxes) {
    const auto expected = brute(min, max);
    const auto got = map.points_in_box(min, max);
    ASSERT_EQ(got.size(), expected.size()) << min.transpose() << " .. " << max.transpose();
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], expected[i]);
  }
  EXPECT_GT(map.points_in_box(boxes[0].first, boxes[0].second).size(), 0u);
  EXPECT_EQ(map.points_in_box(boxes[2].first, boxes[2].second).size(),
            brute(boxes[2].first, boxes[2].second).size());
}

TEST(VoxelMap, AppliesTheSensorPose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(10, 20, 30);
  VoxelMap map(0.05);
  map.insert({Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 0, 2)}, T);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_TRUE(map.points()[0].isApprox(Eigen::Vector3f(10, 21, 30), 1e-6f))
      << map.points()[0].transpose();
  EXPECT_TRUE(map.points()[1].isApprox(Eigen::Vector3f(10, 20, 32), 1e-6f))
      << map.points()[1].transpose();
}

TEST(VoxelMap, AveragesPointsAndIntensitiesPerVoxel) {
  VoxelMap map(1.0);
  const std::vector<Eigen::Vector3f> points = {{0.2f, 0.2f, 0.2f}, {0.4f, 0.6f, 0.8f}};
  const std::vector<std::uint8_t> intensity = {100, 200};
  map.insert(points, Eigen::Isometry3d::Identity(), &intensity);
  map.insert({{0.3f, 0.4f, 0.5f}}, Eigen::Isometry3d::Identity());  // no intensity
  ASSERT_EQ(map.size(), 1u);
  const Voxel& v = map.voxels()[0];
  EXPECT_EQ(v.hits, 3u);
  EXPECT_EQ(v.intensity_hits, 2u);
  EXPECT_FLOAT_EQ(map.surface(v).intensity, 150.0f);
  EXPECT_TRUE(map.centroid(v).isApprox(Eigen::Vector3f(0.3f, 0.4f, 0.5f), 1e-6f));
  const std::vector<std::uint8_t> short_intensity = {1};
  EXPECT_THROW(map.insert(points, Eigen::Isometry3d::Identity(), &short_intensity),
               std::invalid_argument);
}

TEST(VoxelMap, SkipsNonFiniteAndFarPoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  VoxelMap map(0.05);
  map.insert({{nan, 0, 0}, {1, 1, 1}, {0, inf, 0}, {0, 0, 1e9f}, {-1e9f, 0, 0}},
             Eigen::Isometry3d::Identity());
  EXPECT_EQ(map.size(), 1u);
  EXPECT_EQ(map.points_inserted(), 1u);
  // The packable extent is +-2^20 voxels: just inside fuses, just outside does not.
  VoxelMap edge(1.0);
  edge.insert({{1048575.5f, 0, 0}, {-1048576.0f, 0, 0}, {1048576.0f, 0, 0}},
              Eigen::Isometry3d::Identity());
  EXPECT_EQ(edge.size(), 2u);
}

TEST(VoxelMap, DeterministicAndInFirstHitOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  std::vector<std::vector<Eigen::Vector3f>> scans(5);
  for (auto& scan : scans)
    for (int i = 0; i < 20000; ++i) scan.emplace_back(u(rng), u(rng), u(rng));
  auto fuse = [&] {
    VoxelMap map(0.1);
    for (const auto& scan : scans) map.insert(scan, some_pose());
    return map.points();
  };
  const auto a = fuse(), b = fuse();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // bit for bit

  VoxelMap map(1.0);
  map.insert({{5.5f, 0, 0}, {0.5f, 0, 0}, {5.6f, 0, 0}, {-3.5f, 0, 0}},
             Eigen::Isometry3d::Identity());
  const auto points = map.points();
  ASSERT_EQ(points.size(), 3u);
  EXPECT_NEAR(points[0].x(), 5.55f, 1e-5f);
  EXPECT_NEAR(points[1].x(), 0.5f, 1e-6f);
  EXPECT_NEAR(points[2].x(), -3.5f, 1e-6f);
}

TEST(VoxelMap, GrowsPastItsInitialTable) {
  // 100,000 distinct voxels: several rehashes; every voxel still found exactly once.
  std::vector<Eigen::Vector3f> points;
  for (int x = 0; x < 50; ++x)
    for (int y = 0; y < 50; ++y)
      for (int z = 0; z < 40; ++z) points.emplace_back(x + 0.5f, y + 0.5f, z + 0.5f);
  VoxelMap map(1.0);
  map.insert(points, Eigen::Isometry3d::Identity());
  map.insert(points, Eigen::Isometry3d::Identity());
  EXPECT_EQ(map.size(), points.size());
  EXPECT_EQ(map.points_inserted(), 2 * points.size());
  for (const Voxel& v : map.voxels()) ASSERT_EQ(v.hits, 2u);
  EXPECT_EQ(map.points(), points);
  VoxelMap reserved(1.0);
  reserved.reserve(points.size());
  reserved.insert(points, Eigen::Isometry3d::Identity());
  EXPECT_EQ(reserved.points(), points);
}

}  // namespace voxel_map_test
}  // namespace comap::map
