#include "landmarks/colour_cone.h"

#include <gtest/gtest.h>

#include "landmarks/region_colour.h"

namespace comap::master::landmarks {
namespace colour_cone_test {

// One row of OpenCV HSV pixels.
cv::Mat row(std::initializer_list<cv::Vec3b> pixels) {
  cv::Mat m(1, static_cast<int>(pixels.size()), CV_8UC3);
  int x = 0;
  for (const cv::Vec3b& p : pixels) m.at<cv::Vec3b>(0, x++) = p;
  return m;
}

TEST(ColourCone, HuesAcrossZeroAreCloseAndGreysAreCloseWhateverTheirHue) {
  // Red at 2 and 358 degrees, green at 120; two greys (S = 4) of opposite hues.
  const cv::Mat hsv =
      row({{1, 200, 150}, {179, 200, 150}, {60, 200, 150}, {0, 4, 90}, {90, 4, 90}});
  const ConeFeatures f = cone_features(hsv, cv::Mat(1, 5, CV_8U, cv::Scalar(0)), 1.0f, 0.5f);
  EXPECT_LT(f.distance2(0, 1), 100.0f);
  EXPECT_GT(f.distance2(0, 2), 100.0f * 100.0f);
  EXPECT_LT(f.distance2(3, 4), 9.0f);  // 3 units, a quarter of the level-1 tolerance
  EXPECT_EQ(f.edge, (std::vector<std::uint8_t>{0, 0, 0, 0, 0}));
}

TEST(ColourCone, TheGainScalesEveryFeature) {
  const cv::Mat hsv = row({{60, 100, 80}});
  const cv::Mat edges(1, 1, CV_8U, cv::Scalar(255));
  const ConeFeatures one = cone_features(hsv, edges, 1.0f, 0.5f);
  const ConeFeatures two = cone_features(hsv, edges, 2.0f, 0.5f);
  EXPECT_FLOAT_EQ(two.a[0], 2.0f * one.a[0]);
  EXPECT_FLOAT_EQ(two.v[0], 2.0f * one.v[0]);
  EXPECT_FLOAT_EQ(one.v[0], 40.0f);
  EXPECT_EQ(one.edge[0], 1);
}

TEST(RegionColour, MeanHueOfARegionAcrossZeroDegrees) {
  const cv::Mat hsv = row({{2, 200, 150}, {178, 200, 150}, {60, 200, 150}});
  const cv::Mat bgr(1, 3, CV_8UC3, cv::Scalar(10, 20, 30));
  UnionFind forest(3);
  forest.unite(0, 1);
  const std::vector<RegionColour> c = region_colours(hsv, bgr, {0, 0, 0}, forest);
  EXPECT_EQ(c[0].n, 2);
  EXPECT_LT(std::min(c[0].hue_deg(), 360.0 - c[0].hue_deg()), 1.0);
  EXPECT_NEAR(c[2].hue_deg(), 120.0, 1.0);
  EXPECT_DOUBLE_EQ(c[0].mean_v(), 150.0);
  EXPECT_DOUBLE_EQ(c[0].r / c[0].n, 30.0);
}

}  // namespace colour_cone_test
}  // namespace comap::master::landmarks
