// Rebuilding the fused map (common/map/voxel_map.h) from stored scans, as a restarting master
// does: a new VoxelMap, every scan inserted at its stored pose, one after the other, on one
// core. 100 and 1000 scans of 48,000 points (RoSi, 120 x 400) each.
//
// The scans, seeded: a building of identical 8 x 4.5 x 3 m rooms in a row along x, 10 m
// apart, ten scans per room from ten sensor positions and headings (the same ten in every
// room), 5 mm range noise and an intensity per point; scan i is taken in room i / 10, so the
// map grows with the scans (100 scans: 10 rooms, 1000 scans: 100 rooms). The ten distinct
// point sets are shared between the rooms (the stored scans differ in pose only), which keeps
// the benchmark's memory at 10 scans, not 1000; the map does the same work either way.
// Counters: ms per rebuild (real time), ms_per_scan, points/s, voxels.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "geometry/pose.h"
#include "map/scan_points.h"
#include "map/voxel_map.h"
#include "range/range_image.h"

namespace {

namespace map_rebuild_bench {

using comap::map::ScanPoints;
using comap::map::VoxelMap;
using comap::range::RosiModel;

constexpr int kDistinctScans = 10;
constexpr double kRoomPitch = 10.0;  // m between the rooms' origins along x

struct StoredScan {
  const ScanPoints* points;
  Eigen::Isometry3d T_world_sensor;
};

// Sensor position k of a room (room frame: the room spans [0, 8] x [0, 4.5] x [0, 3]).
Eigen::Isometry3d sensor_in_room(int k) {
  std::mt19937 rng(300 + k);
  std::uniform_real_distribution<double> x(1.0, 7.0), y(1.0, 3.5), yaw(-M_PI, M_PI);
  return comap::geometry::planar_pose(x(rng), y(rng), 1.2, yaw(rng));
}

// A RoSi scan of the room from sensor position k: 48,000 points, 5 mm noise, intensities.
ScanPoints room_scan(int k) {
  const RosiModel model;
  comap::range::RangeImage image = model.empty_image();
  const Eigen::Isometry3d T_room_sensor = sensor_in_room(k);
  const Eigen::Matrix3d R = T_room_sensor.linear();
  const Eigen::Vector3d o = T_room_sensor.translation();
  const Eigen::Array3d lo(0.0, 0.0, 0.0), hi(8.0, 4.5, 3.0);
  std::mt19937 rng(400 + k);
  std::normal_distribution<double> noise(0.0, model.range_noise);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const Eigen::Array3d d =
          (R *
           comap::range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]).cast<double>())
              .array();
      double t = std::numeric_limits<double>::infinity();  // to the wall the ray leaves by
      for (int a = 0; a < 3; ++a) {
        if (d[a] > 1e-9) t = std::min(t, (hi[a] - o[a]) / d[a]);
        if (d[a] < -1e-9) t = std::min(t, (lo[a] - o[a]) / d[a]);
      }
      image.ranges[static_cast<std::size_t>(r) * image.cols + c] =
          static_cast<float>(t + noise(rng));
    }
  ScanPoints scan;
  scan.points = comap::range::to_points(image);
  std::uniform_int_distribution<int> intensity(0, 255);
  scan.intensities.resize(scan.points.size());
  for (auto& i : scan.intensities) i = static_cast<std::uint8_t>(intensity(rng));
  return scan;
}

const std::vector<ScanPoints>& distinct_scans() {
  static const std::vector<ScanPoints> scans = [] {
    std::vector<ScanPoints> out;
    for (int k = 0; k < kDistinctScans; ++k) out.push_back(room_scan(k));
    return out;
  }();
  return scans;
}

std::vector<StoredScan> stored_scans(int count) {
  std::vector<StoredScan> out;
  for (int i = 0; i < count; ++i) {
    const int room = i / kDistinctScans, k = i % kDistinctScans;
    Eigen::Isometry3d T_world_room = Eigen::Isometry3d::Identity();
    T_world_room.translation() = Eigen::Vector3d(kRoomPitch * room, 0.0, 0.0);
    out.push_back({&distinct_scans()[k], T_world_room * sensor_in_room(k)});
  }
  return out;
}

void BM_VoxelMap_RebuildFromStoredScans(benchmark::State& state) {
  const auto scans = stored_scans(static_cast<int>(state.range(0)));
  const double leaf = VoxelMap::voxel_size_for(RosiModel{}.range_noise);
  std::size_t voxels = 0, points = 0;
  for (const auto& s : scans) points += s.points->points.size();
  for (auto _ : state) {
    VoxelMap map(leaf);
    for (const auto& s : scans) map.insert(*s.points, s.T_world_sensor);
    voxels = map.size();
    benchmark::DoNotOptimize(map.voxels().data());
  }
  state.counters["scans"] = static_cast<double>(scans.size());
  state.counters["points_per_scan"] = static_cast<double>(points) / scans.size();
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["leaf_m"] = leaf;
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(points) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  // kIsRate | kInvert: seconds / value = ms per scan.
  state.counters["ms_per_scan"] = benchmark::Counter(
      static_cast<double>(scans.size()) * static_cast<double>(state.iterations()) / 1e3,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_VoxelMap_RebuildFromStoredScans)
    ->ArgName("scans")
    ->Arg(100)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace map_rebuild_bench

}  // namespace
