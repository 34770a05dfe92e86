// Level-1 growth on small drawn HSV images (region scale, no gain).
#include "landmarks/region_growing_level1.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace comap::master::landmarks {
namespace region_growing_level1_test {

constexpr int kWidth = 20, kHeight = 10;

// A uniform blue (H = 220 deg, S = 200, V = 150) image without edges.
cv::Mat blue_image() { return cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(110, 200, 150)); }
cv::Mat no_edges() { return cv::Mat(kHeight, kWidth, CV_8U, cv::Scalar(0)); }

UnionFind grow(const cv::Mat& hsv, const cv::Mat& edges) {
  const RegionGrowingOptions options;
  return grow_level1(cone_features(hsv, edges, 1.0f, options.value_weight),
                     level1_tolerances(options, 1.0, 0.0));
}

int pixel(int x, int y) { return y * kWidth + x; }

TEST(RegionGrowingLevel1, AUniformImageIsOneRegion) {
  const cv::Mat edges = no_edges();
  UnionFind forest = grow(blue_image(), edges);
  EXPECT_EQ(forest.find(pixel(0, 0)), forest.find(pixel(kWidth - 1, kHeight - 1)));
  EXPECT_EQ(count_regions(std::vector<std::uint8_t>(kWidth * kHeight, 0), forest), 1);
}

TEST(RegionGrowingLevel1, StopsAtAnEdgePixel) {
  cv::Mat edges = no_edges();
  edges.col(10).setTo(255);  // an edge line through the uniform colour
  UnionFind forest = grow(blue_image(), edges);
  EXPECT_NE(forest.find(pixel(9, 5)), forest.find(pixel(11, 5)));
  EXPECT_EQ(forest.find(pixel(0, 0)), forest.find(pixel(9, 9)));
  EXPECT_EQ(forest.find(pixel(11, 0)), forest.find(pixel(19, 9)));
  // The edge pixel belongs to no region: it stays its own root.
  EXPECT_EQ(forest.find(pixel(10, 5)), pixel(10, 5));
  std::vector<std::uint8_t> edge(kWidth * kHeight, 0);
  for (int y = 0; y < kHeight; ++y) edge[pixel(10, y)] = 1;
  EXPECT_EQ(count_regions(edge, forest), 2);
}

TEST(RegionGrowingLevel1, StopsAtAColourStep) {
  cv::Mat hsv = blue_image();
  hsv.colRange(10, kWidth).setTo(cv::Scalar(110, 200, 110));  // darker blue, no edge
  UnionFind forest = grow(hsv, no_edges());
  EXPECT_NE(forest.find(pixel(9, 5)), forest.find(pixel(10, 5)));
  EXPECT_EQ(forest.find(pixel(10, 0)), forest.find(pixel(19, 9)));
}

TEST(RegionGrowingLevel1, TheMeanToleranceStopsASlowDrift) {
  // Every column one small step brighter: each step is within the neighbour tolerance, the
  // whole ramp is not within the mean tolerance.
  cv::Mat hsv(kHeight, kWidth, CV_8UC3);
  for (int x = 0; x < kWidth; ++x) hsv.col(x).setTo(cv::Scalar(0, 0, 40 + 8 * x));
  UnionFind forest = grow(hsv, no_edges());
  EXPECT_EQ(forest.find(pixel(0, 0)), forest.find(pixel(1, 0)));
  EXPECT_NE(forest.find(pixel(0, 0)), forest.find(pixel(kWidth - 1, 0)));
}

TEST(RegionGrowingLevel1, TolerancesNeverGoBelowTheAmplifiedNoise) {
  const RegionGrowingOptions options;
  const Level1Tolerances quiet = level1_tolerances(options, 1.0, 0.5);
  EXPECT_FLOAT_EQ(quiet.neighbour, options.level1_tolerance);
  EXPECT_FLOAT_EQ(quiet.mean, options.mean_tolerance);
  const Level1Tolerances night = level1_tolerances(options, 3.0, 2.0);  // noise 6 after gain
  EXPECT_FLOAT_EQ(night.neighbour, options.noise_factor * 6.0f);
  EXPECT_FLOAT_EQ(night.mean, options.mean_noise_factor * 6.0f);
}

}  // namespace region_growing_level1_test
}  // namespace comap::master::landmarks
