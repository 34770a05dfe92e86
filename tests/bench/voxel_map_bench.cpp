// Fusing one RoSi scan (120 x 400 = 48,000 points) into the global map: comap's VoxelMap
// against PCL's VoxelGrid on the same points at the same leaf size. The master's budget is
// well under 3 ms per scan on one core.
#include <benchmark/benchmark.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "geometry/pose.h"
#include "map/voxel_map.h"
#include "range/range_image.h"

namespace {

using comap::map::VoxelMap;
using comap::range::RangeImage;
using comap::range::RosiModel;

// A RoSi scan of a box-shaped room (8 x 4.5 x 3 m, sensor off-centre), 5 mm range noise,
// seeded: every run fuses the same 48,000 points in scan order.
const std::vector<Eigen::Vector3f>& room_scan() {
  static const std::vector<Eigen::Vector3f> points = [] {
    const RosiModel model;
    RangeImage image = model.empty_image();
    const Eigen::Array3f lo(-3.0f, -2.0f, -1.2f), hi(5.0f, 2.5f, 1.8f);
    std::mt19937 rng(2024);
    std::normal_distribution<float> noise(0.0f, static_cast<float>(model.range_noise));
    for (int r = 0; r < image.rows; ++r)
      for (int c = 0; c < image.cols; ++c) {
        const Eigen::Array3f d =
            comap::range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]).array();
        // Distance to the first wall the ray leaves the room through.
        float t = std::numeric_limits<float>::infinity();
        for (int k = 0; k < 3; ++k) {
          if (d[k] > 1e-6f) t = std::min(t, hi[k] / d[k]);
          if (d[k] < -1e-6f) t = std::min(t, lo[k] / d[k]);
        }
        image.ranges[static_cast<std::size_t>(r) * image.cols + c] = t + noise(rng);
      }
    return comap::range::to_points(image);
  }();
  return points;
}

Eigen::Isometry3d sensor_pose(double yaw) {
  return comap::geometry::planar_pose(1.0, 0.5, 0.6, yaw);
}

double leaf_size() { return VoxelMap::voxel_size_for(RosiModel{}.range_noise); }

void set_counters(benchmark::State& state, std::size_t points, std::size_t voxels) {
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(points) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(points);
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["leaf_m"] = leaf_size();
  state.counters["voxel_bytes"] = sizeof(comap::map::Voxel);
}

// One scan into an empty map (allocation and every voxel new): what VoxelGrid does.
void BM_VoxelMap_FuseScan_EmptyMap(benchmark::State& state) {
  const auto& points = room_scan();
  const Eigen::Isometry3d T = sensor_pose(0.3);
  std::size_t voxels = 0;
  for (auto _ : state) {
    VoxelMap map(leaf_size());
    map.insert(points, T);
    voxels = map.size();
    benchmark::DoNotOptimize(map.voxels().data());
  }
  set_counters(state, points.size(), voxels);
}
BENCHMARK(BM_VoxelMap_FuseScan_EmptyMap)->Unit(benchmark::kMillisecond);

// The master's steady state: one more scan into a map that already holds 20 scans taken
// at other headings (most voxels exist, some are new).
void BM_VoxelMap_FuseScan_IntoMap(benchmark::State& state) {
  const auto& points = room_scan();
  VoxelMap map(leaf_size());
  for (int i = 0; i < 20; ++i) map.insert(points, sensor_pose(0.3 * i));
  const Eigen::Isometry3d T = sensor_pose(0.15);
  for (auto _ : state) {
    map.insert(points, T);
    benchmark::DoNotOptimize(map.voxels().data());
  }
  set_counters(state, points.size(), map.size());
}
BENCHMARK(BM_VoxelMap_FuseScan_IntoMap)->Unit(benchmark::kMillisecond);

// What a pose-graph correction costs: one scan of that 20-scan map moved to a nearby pose
// (remove at the old pose, insert at the new), and back, so the map stays the same size.
void BM_VoxelMap_MoveScan_InMap(benchmark::State& state) {
  comap::map::ScanPoints scan;
  scan.points = room_scan();
  VoxelMap map(leaf_size());
  for (int i = 0; i < 20; ++i) map.insert(scan, sensor_pose(0.3 * i));
  const Eigen::Isometry3d a = sensor_pose(0.3 * 7), b = sensor_pose(0.3 * 7 + 0.01);
  bool there = false;
  for (auto _ : state) {
    there ? map.move(scan, b, a) : map.move(scan, a, b);
    there = !there;
    benchmark::DoNotOptimize(map.voxels().data());
  }
  set_counters(state, scan.points.size(), map.size());
}
BENCHMARK(BM_VoxelMap_MoveScan_InMap)->Unit(benchmark::kMillisecond);

// PCL's VoxelGrid on the same points at the same leaf size. It gets them already in the
// world frame (the transform is done outside the timing), so the comparison favours PCL.
void BM_PclVoxelGrid_FuseScan(benchmark::State& state) {
  const auto& points = room_scan();
  const Eigen::Isometry3f T = sensor_pose(0.3).cast<float>();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3f q = T * p;
    cloud->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  }
  const float leaf = static_cast<float>(leaf_size());
  std::size_t voxels = 0;
  for (auto _ : state) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(cloud);
    pcl::PointCloud<pcl::PointXYZ> out;
    grid.filter(out);
    voxels = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  set_counters(state, points.size(), voxels);
}
BENCHMARK(BM_PclVoxelGrid_FuseScan)->Unit(benchmark::kMillisecond);

}  // namespace
