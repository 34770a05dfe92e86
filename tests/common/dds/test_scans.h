#pragma once
// A small deterministic scan for adapter tests.
#include <random>

#include "geometry/pose.h"
#include "scan/scan_record.h"

namespace comap::testing_support {

inline scan::ScanRecord make_test_scan(std::uint32_t seq, int rows = 12, int cols = 40,
                                       std::uint64_t seed = 1) {
  range::RosiModel model;
  model.rows = rows;
  model.beams = cols;
  scan::ScanRecord record;
  record.robot_id = "rosi-1";
  record.seq = seq;
  record.stamp = from_nanoseconds(1'700'000'000'000'000'000 + seq);
  record.T_world_robot = geometry::planar_pose(1.0, 2.0, 0.0, 0.3);
  record.T_robot_sensor = geometry::planar_pose(0.2, 0.0, 0.6, 0.0);
  record.image = model.empty_image();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> r(0.5f, 7.5f);
  for (auto& d : record.image.ranges) d = std::round(r(rng) * 1000.0f) / 1000.0f;
  record.image.intensities.assign(record.image.size(), 100);
  scan::Feature door;
  door.feature_class = "door";
  door.centre = {3, 1, 1};
  door.size = {0.9, 2.0};
  door.confidence = 0.8f;
  record.features.push_back(door);
  return record;
}

}  // namespace comap::testing_support
