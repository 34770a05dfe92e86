#include "rosi_simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "geometry/pose.h"
#include "test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace rosi_simulator_test {

// One large wall: the plane x = distance facing -x, everything else far away.
World plane_world(double reflectivity = 0.8, double distance = 3.0) {
  WorldSpec spec;
  spec.footprint_min = {-50, -50};
  spec.footprint_max = {50, 50};
  spec.floor.height = -40.0;
  spec.ceiling.height = 40.0;
  Wall wall;
  wall.from = {distance + 0.1, -30};
  wall.to = {distance + 0.1, 30};
  wall.thickness = 0.2;
  wall.material = Material{"grey", {128, 128, 128}, reflectivity};
  spec.walls.push_back(wall);
  return World(spec);
}

// Expected range to the plane x = 3 of the beam (theta, phi) from the origin, sensor x
// along world x: r cos(theta) = 3.
double plane_range(float theta) { return 3.0 / std::cos(static_cast<double>(theta)); }

TEST(SimulateScan, ExactRangesWithoutNoise) {
  range::RosiModel model;
  model.range_noise = 0.0;
  const World world = plane_world();
  const auto image =
      simulate_scan(world, model, Eigen::Isometry3d::Identity(), ScanNoise::none(), 1);
  ASSERT_TRUE(image.is_consistent());
  ASSERT_EQ(image.intensities.size(), image.size());
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      ASSERT_NEAR(image.range(r, c), plane_range(image.beam_angles[c]), 1e-5) << r << "," << c;
}

TEST(SimulateScan, GaussianNoiseHasTheModelSigma) {
  const range::RosiModel model;  // 5 mm
  const World world = plane_world();
  ScanNoise noise;  // 1 mm quantization, dropouts on
  const auto image = simulate_scan(world, model, Eigen::Isometry3d::Identity(), noise, 42);
  double sum = 0.0, sum2 = 0.0;
  int n = 0, dropped = 0;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const float d = image.range(r, c);
      if (d == 0.0f) {
        ++dropped;
        continue;
      }
      // 1 mm quantization.
      ASSERT_NEAR(d * 1000.0, std::round(d * 1000.0), 1e-3);
      const double e = d - plane_range(image.beam_angles[c]);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, model.range_noise, 0.1 * model.range_noise);
  EXPECT_NEAR(mean, 0.0, 2e-4);
  // Incidence at most 50 deg: only the base dropout rate.
  EXPECT_NEAR(static_cast<double>(dropped) / image.size(), noise.dropout, 0.002);
}

TEST(SimulateScan, DeterministicPerSeed) {
  const range::RosiModel model;
  const World world = parse_world(testing::kRoomYaml, "room.yaml");
  const Eigen::Isometry3d T = geometry::planar_pose(2.0, 3.0, 0.6, 0.3);
  const auto a = simulate_scan(world, model, T, ScanNoise{}, 7);
  const auto b = simulate_scan(world, model, T, ScanNoise{}, 7);
  const auto c = simulate_scan(world, model, T, ScanNoise{}, 8);
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_EQ(a.intensities, b.intensities);
  EXPECT_NE(a.ranges, c.ranges);
}

TEST(SimulateScan, NoReturnBeyondMaxRange) {
  range::RosiModel model;
  model.max_range = 2.5;  // the plane is at 3 m or more
  const auto image =
      simulate_scan(plane_world(), model, Eigen::Isometry3d::Identity(), ScanNoise{}, 1);
  for (std::size_t i = 0; i < image.size(); ++i) {
    ASSERT_EQ(image.ranges[i], 0.0f);
    ASSERT_EQ(image.intensities[i], 0);
  }
}

TEST(SimulateScan, DropoutsGrowAtGrazingIncidenceAndOnDarkSurfaces) {
  const range::RosiModel model;
  // Share of lost returns among beams whose incidence on the plane x = at lies in [lo, hi].
  const auto lost_share = [&](const World& w, double at, double yaw_deg, double lo, double hi) {
    const Eigen::Isometry3d pose = geometry::planar_pose(0, 0, 0, yaw_deg * M_PI / 180.0);
    const auto image = simulate_scan(w, model, pose, ScanNoise{}, 3);
    int beams = 0, lost = 0;
    for (int r = 0; r < image.rows; ++r)
      for (int c = 0; c < image.cols; ++c) {
        const Eigen::Vector3d d =
            pose.linear() *
            range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]).cast<double>();
        const double incidence = std::acos(std::clamp(d.x(), -1.0, 1.0)) * 180.0 / M_PI;
        if (d.x() <= 0.0 || at / d.x() > model.max_range - 0.05) continue;
        if (incidence < lo || incidence > hi) continue;
        ++beams;
        if (image.range(r, c) == 0.0f) ++lost;
      }
    EXPECT_GT(beams, 500);
    return static_cast<double>(lost) / beams;
  };
  const double head_on = lost_share(plane_world(), 3.0, 0.0, 0.0, 50.0);
  // Turned 60 deg towards a plane 1 m away: incidences within range reach 83 deg.
  const double grazing = lost_share(plane_world(0.8, 1.0), 1.0, 60.0, 76.0, 83.0);
  const double dark = lost_share(plane_world(0.03), 3.0, 0.0, 0.0, 50.0);
  EXPECT_LT(head_on, 0.005);
  EXPECT_GT(grazing, 0.05);
  EXPECT_GT(dark, 0.3);
}

TEST(SimulateScan, IntensityFollowsReflectivityAndIncidence) {
  EXPECT_GT(return_intensity(0.8, 1.0, 2.0, 8.0), return_intensity(0.3, 1.0, 2.0, 8.0));
  EXPECT_GT(return_intensity(0.8, 1.0, 2.0, 8.0), return_intensity(0.8, 0.3, 2.0, 8.0));
  EXPECT_GT(return_intensity(0.8, 1.0, 2.0, 8.0), return_intensity(0.8, 1.0, 7.0, 8.0));
  EXPECT_LE(return_intensity(1.0, 1.0, 0.0, 8.0), 255.0);
  const auto image = simulate_scan(plane_world(), range::RosiModel{}, Eigen::Isometry3d::Identity(),
                                   ScanNoise::none(), 1);
  // Head-on centre beam vs the fan edge.
  const int mid = image.cols / 2;
  EXPECT_GT(image.intensities[mid], image.intensities[0]);
  EXPECT_GT(image.intensities[0], 0);
}

}  // namespace rosi_simulator_test
}  // namespace comap::sim
