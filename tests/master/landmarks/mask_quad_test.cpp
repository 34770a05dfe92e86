#include "landmarks/mask_quad.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace comap::master::landmarks {
namespace mask_quad_test {

TEST(MaskQuad, ARectangleGivesItsPixelEdges) {
  cv::Mat mask(60, 40, CV_8U, cv::Scalar(0));
  mask(cv::Rect(5, 8, 20, 40)).setTo(255);
  std::array<double, 4> off{};
  const auto q = mask_quad(mask, cv::Point(100, 200), &off);
  EXPECT_NEAR(q[0].x, 104.5f, 1e-4);
  EXPECT_NEAR(q[0].y, 207.5f, 1e-4);
  EXPECT_NEAR(q[2].x, 124.5f, 1e-4);
  EXPECT_NEAR(q[2].y, 247.5f, 1e-4);
  for (double o : off) EXPECT_EQ(o, 0.0);
}

TEST(MaskQuad, ATiltedQuadrilateralGivesItsCornersAndANotchedSideIsOffLine) {
  // A parallelogram leaning right by 1 px every 10 rows, with a notch out of its left side.
  cv::Mat mask(120, 80, CV_8U, cv::Scalar(0));
  const std::vector<cv::Point> poly = {{10, 10}, {50, 10}, {60, 110}, {20, 110}};
  cv::fillConvexPoly(mask, poly, cv::Scalar(255));
  std::array<double, 4> straight{};
  const auto q = mask_quad(mask, cv::Point(0, 0), &straight);
  EXPECT_NEAR(q[0].x, 10.0, 1.0);
  EXPECT_NEAR(q[0].y, 10.0, 1.0);
  EXPECT_NEAR(q[2].x, 60.0, 1.0);
  EXPECT_NEAR(q[2].y, 110.0, 1.0);
  EXPECT_LT(straight[0], 0.05);
  mask(cv::Rect(0, 40, 30, 30)).setTo(0);  // the notch
  std::array<double, 4> notched{};
  mask_quad(mask, cv::Point(0, 0), &notched);
  EXPECT_GT(notched[0], 0.2);
  EXPECT_LT(notched[1], 0.05);
}

TEST(MaskQuad, AnEmptyMaskGivesNothing) {
  const auto q = mask_quad(cv::Mat(10, 10, CV_8U, cv::Scalar(0)), cv::Point(5, 5));
  for (const auto& p : q) EXPECT_EQ(p, cv::Point2f(0, 0));
}

}  // namespace mask_quad_test
}  // namespace comap::master::landmarks
