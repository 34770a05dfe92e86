// The voxel map's surface elements (normal, colour, counts) and the exact removal and move
// of a scan (map/voxel_map.h).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

#include "map/scan_points.h"
#include "map/voxel_map.h"

namespace comap::map {
namespace voxel_map_surface_test {

Eigen::Isometry3d pose(double yaw, double pitch, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

// A scan of a box room (walls at +-2.5 m, floor and ceiling at -1 / +1.5 m) from near the
// origin: points in the sensor frame, with 5 mm noise along the ray, intensities and colours
// (every fourth point unseen by the camera).
ScanPoints room_scan(std::uint32_t seed, std::size_t n = 30000) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.005f);
  std::uniform_int_distribution<int> byte(0, 255);
  const Eigen::Array3f lo(-2.5f, -2.5f, -1.0f), hi(2.5f, 2.5f, 1.5f);
  ScanPoints scan;
  while (scan.points.size() < n) {
    Eigen::Vector3f d(u(rng), u(rng), u(rng));
    if (d.norm() < 0.1f) continue;
    d.normalize();
    float t = 1e9f;
    for (int k = 0; k < 3; ++k) {
      if (d[k] > 1e-6f) t = std::min(t, hi[k] / d[k]);
      if (d[k] < -1e-6f) t = std::min(t, lo[k] / d[k]);
    }
    scan.points.push_back(d * (t + noise(rng)));
    scan.intensities.push_back(static_cast<std::uint8_t>(byte(rng)));
    for (int k = 0; k < 3; ++k) scan.colours_rgb.push_back(static_cast<std::uint8_t>(byte(rng)));
    scan.colour_seen.push_back(scan.points.size() % 4 != 0);
  }
  return scan;
}

// Everything a voxel holds but its bookkeeping stamp.
void expect_same_voxel(const Voxel& a, const Voxel& b) {
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.hits, b.hits);
  EXPECT_EQ(a.intensity_hits, b.intensity_hits);
  EXPECT_EQ(a.colour_hits, b.colour_hits);
  EXPECT_EQ(a.scans, b.scans);
  EXPECT_EQ(a.sum, b.sum);
  EXPECT_EQ(a.sum_sq, b.sum_sq);
  EXPECT_EQ(a.intensity_sum, b.intensity_sum);
  EXPECT_EQ(a.colour_sum, b.colour_sum);
}

// The two maps hold the same voxels (as sets: order may differ), and every voxel's hash
// lookup still works (points_in_box on a tiny box around each mean answers it).
void expect_same_map(const VoxelMap& a, const VoxelMap& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.points_inserted(), b.points_inserted());
  std::map<std::uint64_t, const Voxel*> by_key;
  for (const Voxel& v : b.voxels()) by_key[v.key] = &v;
  ASSERT_EQ(by_key.size(), b.size()) << "a key twice in one map";
  for (const Voxel& v : a.voxels()) {
    const auto it = by_key.find(v.key);
    ASSERT_NE(it, by_key.end()) << "voxel " << v.key << " only in the first map";
    expect_same_voxel(v, *it->second);
    // Equal sums give equal figures, bit for bit.
    ASSERT_EQ(a.centroid(v), b.centroid(*it->second));
  }
}

TEST(VoxelMapMove, MovingAScanEqualsFusingItAtItsNewPose) {
  const ScanPoints A = room_scan(1), B = room_scan(2), C = room_scan(3);
  const Eigen::Isometry3d TA = pose(0.1, 0.0, {0.0, 0.0, 0.0});
  const Eigen::Isometry3d TB = pose(0.9, 0.05, {0.3, -0.2, 0.1});
  const Eigen::Isometry3d TB2 = pose(0.93, 0.04, {0.32, -0.17, 0.1});  // a pose-graph nudge
  const Eigen::Isometry3d TC = pose(-0.6, 0.0, {-0.4, 0.3, 0.0});

  VoxelMap moved(0.035);
  moved.insert(A, TA);
  moved.insert(B, TB);
  moved.insert(C, TC);
  const std::size_t before = moved.size();
  moved.move(B, TB, TB2);

  VoxelMap fresh(0.035);
  fresh.insert(A, TA);
  fresh.insert(B, TB2);
  fresh.insert(C, TC);
  expect_same_map(moved, fresh);
  // The move did delete voxels only B had, and made new ones (else it proves little).
  VoxelMap without_b(0.035);
  without_b.insert(A, TA);
  without_b.insert(C, TC);
  EXPECT_LT(without_b.size() + 1000, before);
  EXPECT_NE(moved.size(), before);
  // Removing B' leaves exactly A and C; removing them too leaves nothing.
  moved.remove(B, TB2);
  expect_same_map(moved, without_b);
  moved.remove(A, TA);
  moved.remove(C, TC);
  EXPECT_TRUE(moved.empty());
  EXPECT_EQ(moved.points_inserted(), 0u);
  // The emptied table still works: a fresh fill finds every voxel once.
  moved.insert(A, TA);
  VoxelMap only_a(0.035);
  only_a.insert(A, TA);
  expect_same_map(moved, only_a);
}

TEST(VoxelMapMove, SeededMovesKeepTheMapEqualToAFreshOne) {
  // Random scans at random poses, random moves; after each the map equals a fresh fusion
  // of every scan at its current pose.
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ScanPoints> scans;
  std::vector<Eigen::Isometry3d> poses;
  VoxelMap map(0.05);
  for (std::uint32_t s = 0; s < 5; ++s) {
    scans.push_back(room_scan(100 + s, 8000));
    poses.push_back(pose(3 * u(rng), 0.1 * u(rng), {u(rng), u(rng), 0.2 * u(rng)}));
    map.insert(scans.back(), poses.back());
  }
  for (int step = 0; step < 8; ++step) {
    const std::size_t k = static_cast<std::size_t>(rng() % scans.size());
    const Eigen::Isometry3d next = pose(3 * u(rng), 0.1 * u(rng), {u(rng), u(rng), 0.2 * u(rng)});
    map.move(scans[k], poses[k], next);
    poses[k] = next;
    VoxelMap fresh(0.05);
    for (std::size_t i = 0; i < scans.size(); ++i) fresh.insert(scans[i], poses[i]);
    SCOPED_TRACE("step " + std::to_string(step));
    expect_same_map(map, fresh);
  }
}

TEST(VoxelMapMove, OrderAfterRemovalIsSwapRemoveFromTheHighestPositionDown) {
  VoxelMap map(1.0);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  map.insert({{0.5f, 0, 0}, {1.5f, 0, 0}, {2.5f, 0, 0}, {3.5f, 0, 0}, {4.5f, 0, 0}}, I);
  ScanPoints extra;
  extra.points = {{1.25f, 0, 0}, {5.5f, 0, 0}};
  map.insert(extra, I);
  ScanPoints gone;
  gone.points = {{1.5f, 0, 0}, {3.5f, 0, 0}};  // the first scan's points 1 and 3
  // Positions 0..5 hold x = 0, 1, 2, 3, 4, 5 (voxel 1 shared with `extra`). Removing
  // `gone` empties voxel 3 only: the last voxel (5) takes its place.
  map.remove(gone, I);
  std::vector<float> xs;
  for (const auto& p : map.points()) xs.push_back(p.x());
  EXPECT_EQ(xs, (std::vector<float>{0.5f, 1.25f, 2.5f, 5.5f, 4.5f}));
  // Two voxels emptied at once: the higher (4) goes first, then 0 takes the new last (5).
  ScanPoints two;
  two.points = {{0.5f, 0, 0}, {4.5f, 0, 0}};
  map.remove(two, I);
  xs.clear();
  for (const auto& p : map.points()) xs.push_back(p.x());
  EXPECT_EQ(xs, (std::vector<float>{5.5f, 1.25f, 2.5f}));
}

TEST(VoxelMapMove, SameCallsGiveTheSameOrder) {
  auto build = [] {
    VoxelMap map(0.05);
    const ScanPoints A = room_scan(5, 5000), B = room_scan(6, 5000);
    map.insert(A, pose(0.2, 0, {0, 0, 0}));
    map.insert(B, pose(1.2, 0, {0.1, 0, 0}));
    map.move(A, pose(0.2, 0, {0, 0, 0}), pose(0.25, 0, {0.05, 0, 0}));
    return map.points();
  };
  const auto a = build(), b = build();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

TEST(VoxelMapMove, RemovingWhatWasNotFusedThrowsAndChangesNothing) {
  const ScanPoints A = room_scan(9, 5000);
  const Eigen::Isometry3d T = pose(0.4, 0.0, {0.1, 0.2, 0.0});
  VoxelMap map(0.05);
  map.insert(A, T);
  map.insert(room_scan(10, 5000), pose(1.0, 0.0, {0, 0, 0}));
  const VoxelMap before = map;
  auto unchanged = [&] {
    expect_same_map(map, before);
    ASSERT_EQ(map.points(), before.points());  // the order too
  };
  // A pose the scan was not fused at: some point's voxel is missing.
  EXPECT_THROW(map.remove(A, pose(0.4, 0.0, {5.0, 0.2, 0.0})), std::invalid_argument);
  unchanged();
  // A slightly wrong pose: the voxels exist but the sums do not fit.
  EXPECT_THROW(map.remove(A, pose(0.4001, 0.0, {0.1, 0.2, 0.0})), std::invalid_argument);
  unchanged();
  EXPECT_THROW(map.move(A, pose(0.4001, 0.0, {0.1, 0.2, 0.0}), T), std::invalid_argument);
  unchanged();
  // Removed twice: the second finds counts already spent.
  map.remove(A, T);
  const VoxelMap once = map;
  EXPECT_THROW(map.remove(A, T), std::invalid_argument);
  expect_same_map(map, once);

  // One point, removed from its voxel at another offset: count fits, sums do not.
  VoxelMap one(1.0);
  ScanPoints p, q;
  p.points = {{0.25f, 0.25f, 0.25f}};
  q.points = {{0.75f, 0.25f, 0.25f}};
  one.insert(p, Eigen::Isometry3d::Identity());
  try {
    one.remove(q, Eigen::Isometry3d::Identity());
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sums"), std::string::npos) << e.what();
  }
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one.voxels()[0].hits, 1u);
  EXPECT_EQ(one.voxels()[0].scans, 1u);
  EXPECT_TRUE(one.centroid(one.voxels()[0]).isApprox(Eigen::Vector3f(0.25f, 0.25f, 0.25f)));
  // Intensity the insert did not have: a count would go below zero.
  ScanPoints with_intensity = p;
  with_intensity.intensities = {7};
  EXPECT_THROW(one.remove(with_intensity, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_EQ(one.voxels()[0].hits, 1u);
  one.remove(p, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(one.empty());
}

TEST(VoxelMapMove, SizeMismatchesNameTheField) {
  VoxelMap map(0.05);
  ScanPoints scan = room_scan(4, 100);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  auto message = [&](const ScanPoints& s, int verb) -> std::string {
    try {
      if (verb == 0) map.insert(s, I);
      if (verb == 1) map.remove(s, I);
      if (verb == 2) map.move(s, I, I);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no throw";
  };
  for (int verb = 0; verb < 3; ++verb) {
    SCOPED_TRACE(verb);
    ScanPoints bad = scan;
    bad.intensities.pop_back();
    EXPECT_NE(message(bad, verb).find("intensities has 99 entries for 100 points"),
              std::string::npos)
        << message(bad, verb);
    bad = scan;
    bad.colours_rgb.resize(100);
    EXPECT_NE(message(bad, verb).find("colours_rgb has 100 entries"), std::string::npos);
    bad = scan;
    bad.colour_seen.push_back(1);
    EXPECT_NE(message(bad, verb).find("colour_seen has 101 entries"), std::string::npos);
    bad = scan;
    bad.colour_seen.clear();
    EXPECT_NE(message(bad, verb).find("colours_rgb and colour_seen"), std::string::npos);
    EXPECT_TRUE(map.empty());
  }
  const std::vector<std::uint8_t> short_intensity(3);
  EXPECT_THROW(map.insert(scan.points, I, &short_intensity), std::invalid_argument);
  EXPECT_TRUE(map.empty());
  // Complete arrays, or none at all, are fine.
  ScanPoints bare;
  bare.points = scan.points;
  map.insert(bare, I);
  map.insert(scan, I);
  EXPECT_EQ(map.points_inserted(), 200u);
}

TEST(VoxelMapSurface, NoisyPlaneGivesItsNormalThicknessAndMeans) {
  // A tilted plane through one 10 cm voxel, 2 mm noise along its normal, two scans.
  const Eigen::Vector3f n = Eigen::Vector3f(0.3f, -0.4f, 0.866f).normalized();
  const Eigen::Vector3f a = n.unitOrthogonal(), b = n.cross(a);
  const Eigen::Vector3f c(0.05f, 0.05f, 0.05f);
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(-0.025f, 0.025f);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  VoxelMap map(0.1);
  for (int s = 0; s < 2; ++s) {
    ScanPoints scan;
    for (int i = 0; i < 2000; ++i) {
      scan.points.push_back(c + u(rng) * a + u(rng) * b + noise(rng) * n);
      scan.intensities.push_back(s == 0 ? 100 : 200);
      scan.colours_rgb.insert(scan.colours_rgb.end(), {10, 20, static_cast<std::uint8_t>(30 + s)});
      scan.colour_seen.push_back(i % 2);  // half seen
    }
    map.insert(scan, Eigen::Isometry3d::Identity());
  }
  ASSERT_EQ(map.size(), 1u);
  const VoxelSurface s = map.surface(map.voxels()[0]);
  EXPECT_EQ(s.hits, 4000u);
  EXPECT_EQ(s.scans, 2u);
  EXPECT_EQ(map.voxels()[0].colour_hits, 2000u);
  EXPECT_FLOAT_EQ(s.intensity, 150.0f);
  ASSERT_TRUE(s.has_colour);
  EXPECT_EQ(s.colour, (std::array<std::uint8_t, 3>{10, 20, 31}));  // 30.5 rounds up
  EXPECT_LT((s.position - c).norm(), 0.002f);
  EXPECT_NEAR(s.normal.norm(), 1.0f, 1e-5f);
  EXPECT_GT(s.normal.dot(n), std::cos(2.0f * static_cast<float>(M_PI) / 180.0f)) << s.normal;
  EXPECT_NEAR(s.thickness, 0.002f, 0.0002f);
  EXPECT_EQ(map.surfaces().size(), 1u);
}

TEST(VoxelMapSurface, NormalSignIsFixedAndDegenerateVoxelsHaveNone) {
  VoxelMap map(1.0);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // A plane z = 0.5 seen from above or below gives the same normal (+z: largest positive).
  map.insert({{0.1f, 0.1f, 0.5f}, {0.9f, 0.2f, 0.5f}, {0.5f, 0.9f, 0.5f}, {0.3f, 0.6f, 0.5f}}, I);
  // Collinear points (x = 1.5 .. along y) and a two-point voxel: no normal.
  map.insert({{1.5f, 0.1f, 0.5f}, {1.5f, 0.4f, 0.5f}, {1.5f, 0.9f, 0.5f}}, I);
  map.insert({{2.2f, 0.1f, 0.5f}, {2.7f, 0.4f, 0.2f}}, I);
  ASSERT_EQ(map.size(), 3u);
  const auto s = map.surfaces();
  EXPECT_TRUE(s[0].normal.isApprox(Eigen::Vector3f::UnitZ(), 1e-5f)) << s[0].normal;
  EXPECT_NEAR(s[0].thickness, 0.0f, 1e-5f);
  EXPECT_EQ(s[1].normal, Eigen::Vector3f::Zero());
  EXPECT_EQ(s[2].normal, Eigen::Vector3f::Zero());
  EXPECT_FALSE(s[0].has_colour);
  EXPECT_EQ(s[0].intensity, 0.0f);
  // One scan with several points in a voxel counts once.
  EXPECT_EQ(s[0].scans, 1u);
  EXPECT_EQ(s[0].hits, 4u);
}

TEST(ScanPoints, TakesTheColoursOfTheReturnsInOrder) {
  range::RangeImage image;
  image.rows = 1;
  image.cols = 3;
  image.beam_angles = {-0.1f, 0.0f, 0.1f};
  image.row_angles = {0.0f};
  image.ranges = {1.0f, 0.0f, 2.0f};  // the middle beam did not return
  image.intensities = {5, 6, 7};
  image.colours_rgb = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  image.colour_seen = {1, 1, 0};
  const ScanPoints scan = scan_points(image);
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_EQ(scan.intensities, (std::vector<std::uint8_t>{5, 7}));
  EXPECT_EQ(scan.colours_rgb, (std::vector<std::uint8_t>{1, 2, 3, 7, 8, 9}));
  EXPECT_EQ(scan.colour_seen, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_NEAR(scan.points[1].norm(), 2.0f, 1e-5f);
  image.colours_rgb.clear();
  image.colour_seen.clear();
  EXPECT_TRUE(scan_points(image).colours_rgb.empty());
  EXPECT_TRUE(scan_points(image).colour_seen.empty());
}

}  // namespace voxel_map_surface_test
}  // namespace comap::map
