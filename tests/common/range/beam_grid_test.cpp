#include "range/beam_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "range/range_image.h"

namespace comap::range {
namespace beam_grid_test {

constexpr double kDeg = M_PI / 180.0;

TEST(BeamGrid, TrigonometryAndStepsOfTheRosiImage) {
  const RangeImage image = RosiModel{}.empty_image();
  const BeamGrid grid(image);
  ASSERT_EQ(grid.rows, 120);
  ASSERT_EQ(grid.cols, 400);
  ASSERT_EQ(grid.beam_step.size(), 399u);
  ASSERT_EQ(grid.row_step.size(), 119u);
  for (int c = 0; c < grid.cols; ++c) {
    EXPECT_EQ(grid.cos_theta[c], std::cos(image.beam_angles[c]));
    EXPECT_EQ(grid.sin_theta[c], std::sin(image.beam_angles[c]));
  }
  for (int r = 0; r < grid.rows; ++r) {
    EXPECT_EQ(grid.cos_phi[r], std::cos(image.row_angles[r]));
    EXPECT_EQ(grid.sin_phi[r], std::sin(image.row_angles[r]));
  }
  EXPECT_NEAR(grid.beam_step[0], 0.25 * kDeg, 1e-6);
  EXPECT_NEAR(grid.row_step[0], 1.5 * kDeg, 1e-6);
  // A point on the grid is beam_point() bit for bit; the direction is a unit vector.
  for (int r : {0, 37, 119})
    for (int c : {0, 199, 200, 399}) {
      const Eigen::Vector3f p = grid.point(r, c, 2.5f);
      EXPECT_EQ(p, beam_point(2.5f, image.beam_angles[c], image.row_angles[r]));
      EXPECT_NEAR(grid.direction(r, c).norm(), 1.0f, 1e-6f);
      EXPECT_TRUE((2.5f * grid.direction(r, c)).isApprox(p, 1e-6f));
    }
}

TEST(BeamGrid, TheHalfTurnClosesOnTheMirroredFirstRow) {
  const BeamGrid grid(RosiModel{}.empty_image());
  ASSERT_TRUE(grid.seam);
  EXPECT_NEAR(grid.seam_step, 1.5 * kDeg, 1e-6);
  EXPECT_EQ(grid.mirrored(0), 399);
  EXPECT_EQ(grid.mirrored(150), 249);

  BeamGrid::Neighbour nb[BeamGrid::kMaxNeighbours];
  // Inside: left, right, previous and next row.
  ASSERT_EQ(grid.neighbours(10, 50, nb), 4);
  EXPECT_EQ(nb[0].index, 10 * 400 + 49);
  EXPECT_EQ(nb[1].index, 10 * 400 + 51);
  EXPECT_EQ(nb[2].index, 9 * 400 + 50);
  EXPECT_EQ(nb[3].index, 11 * 400 + 50);
  EXPECT_EQ(nb[0].alpha, grid.beam_step[49]);
  EXPECT_EQ(nb[2].alpha, grid.across(9, 50));
  EXPECT_EQ(nb[3].alpha, grid.across(10, 50));
  EXPECT_NEAR(grid.across(10, 50), std::abs(std::sin(-37.375 * kDeg)) * 1.5 * kDeg, 1e-7);
  // The first row's fifth neighbour is the last row at the mirrored column, and back.
  ASSERT_EQ(grid.neighbours(0, 50, nb), 4);
  EXPECT_EQ(nb[3].index, 119 * 400 + 349);
  EXPECT_EQ(nb[3].alpha, grid.across_seam(50));
  ASSERT_EQ(grid.neighbours(119, 349, nb), 4);
  EXPECT_EQ(nb[3].index, 50);
  // A corner: one along the row, one across, one across the seam.
  ASSERT_EQ(grid.neighbours(0, 0, nb), 3);
  EXPECT_EQ(nb[0].index, 1);
  EXPECT_EQ(nb[1].index, 400);
  EXPECT_EQ(nb[2].index, 119 * 400 + 399);
}

TEST(BeamGrid, TheReturnBeyondANeighbourIsOnTheSameGridLine) {
  const BeamGrid grid(RosiModel{}.empty_image());
  const int i = 10 * 400 + 50;
  EXPECT_EQ(grid.beyond(i, i + 1), i + 2);
  EXPECT_EQ(grid.beyond(i, i - 1), i - 2);
  EXPECT_EQ(grid.beyond(i, i + 400), i + 800);
  EXPECT_EQ(grid.beyond(i, i - 400), i - 800);
  EXPECT_EQ(grid.beyond(1, 0), -1);                 // past the first column
  EXPECT_EQ(grid.beyond(400 + 5, 5), -1);           // past the first row
  EXPECT_EQ(grid.beyond(50, 119 * 400 + 349), -1);  // across the seam
}

TEST(BeamGrid, NoSeamWithoutAHalfTurnOrASymmetricFan) {
  RosiModel model;
  model.rotation_degrees = 170.0;
  const BeamGrid short_turn(model.empty_image());
  EXPECT_FALSE(short_turn.seam);
  BeamGrid::Neighbour nb[BeamGrid::kMaxNeighbours];
  EXPECT_EQ(short_turn.neighbours(0, 50, nb), 3);

  RangeImage lopsided = RosiModel{}.empty_image();
  for (float& theta : lopsided.beam_angles) theta += static_cast<float>(0.1 * kDeg);
  EXPECT_FALSE(BeamGrid(lopsided).seam);

  // A turn the other way closes too, at a negative step.
  RangeImage backwards = RosiModel{}.empty_image();
  for (float& phi : backwards.row_angles) phi = -phi;
  const BeamGrid back(backwards);
  ASSERT_TRUE(back.seam);
  EXPECT_NEAR(back.seam_step, -1.5 * kDeg, 1e-6);
}

TEST(BeamGrid, TheSeamToleranceIsAQuarterStep) {
  // The last row moved by 0.2 of a row step still closes the half turn; by 0.3 it does not.
  for (const double off : {0.2, -0.2, 0.3, -0.3}) {
    RangeImage image = RosiModel{}.empty_image();
    const int last = image.rows - 1;
    // Move every row proportionally so the mean step changes with the last row.
    for (int r = 0; r <= last; ++r)
      image.row_angles[r] = static_cast<float>(r * (178.5 + off * 1.5) / last * kDeg);
    EXPECT_EQ(BeamGrid(image).seam, std::abs(off) < 0.25) << off;
  }
  // The fan: symmetric within a quarter of a beam step.
  for (const double off : {0.2, 0.3}) {
    RangeImage image = RosiModel{}.empty_image();
    image.beam_angles.back() += static_cast<float>(off * 0.25 * kDeg);
    EXPECT_EQ(BeamGrid(image).seam, off < 0.25) << off;
  }
}

TEST(EdgeContinuity, ThresholdGrowsWithRangeAndBeamAngle) {
  const EdgeContinuity continuity{3.0f, 0.02f};
  const float alpha = static_cast<float>(0.25 * kDeg);
  EXPECT_FLOAT_EQ(continuity.max_edge_length(2.0f, alpha), 3.0f * 2.0f * alpha + 0.02f);
  EXPECT_FLOAT_EQ(continuity.max_edge_length(0.0f, alpha), 0.02f);
  // Neighbours on a wall 2 m away are joined; 10 cm of depth between them is a jump.
  const Eigen::Vector3f a(2.0f, 0.0f, 0.0f), b(2.0f, 2.0f * alpha, 0.0f);
  EXPECT_TRUE(continuity.joined(a, b, 2.0f, 2.0f, alpha));
  EXPECT_FALSE(continuity.joined(a, Eigen::Vector3f(2.1f, 2.0f * alpha, 0.0f), 2.0f, 2.1f, alpha));
}

// Every shipped RoSi scan (sim/logs) closes its half turn: the seam joins its last row to the
// first in the triangulation, the texture's z-buffer and the feature region growing.
TEST(BeamGrid, EveryShippedRosiScanClosesItsHalfTurn) {
  namespace fs = std::filesystem;
  int scans = 0;
  for (const auto& entry : fs::directory_iterator(COMAP_SOURCE_ROOT "/sim/logs")) {
    if (entry.path().extension() != ".mcap") continue;
    dds::ScanLogReader reader(entry.path().string());
    while (auto sample = reader.next()) {
      const BeamGrid grid(dds::from_wire(*sample).image);
      EXPECT_TRUE(grid.seam) << entry.path();
      EXPECT_NEAR(grid.seam_step, 1.5 * kDeg, 1e-6);
      ++scans;
    }
  }
  EXPECT_GE(scans, 20);
}

}  // namespace beam_grid_test
}  // namespace comap::range
