#include "landmarks/outline_matching.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "stereo_scene.h"

namespace comap::master::landmarks {
namespace outline_matching_test {

using testing::SlantedScene;

TEST(OutlineMatching, RowsGiveTheMasksFirstAndLastPixel) {
  // A 20 x 40 box whose mask is a parallelogram leaning right by one pixel every 4 rows.
  const cv::Rect box(100, 50, 20, 40);
  cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y) mask.row(y).colRange(y / 4, y / 4 + 10).setTo(255);
  const RegionStereoOptions o;
  const OutlineRows rows = outline_rows(mask, box, box, 480, o);
  ASSERT_GE(rows.size(), 15u);
  EXPECT_EQ(rows.y.front(), box.y + o.half_rows);  // 5 % of 40 rows is below half_rows
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows.y[i] - rows.y.front(), static_cast<int>(i) * o.row_step);
    EXPECT_EQ(rows.first[i], box.x + (rows.y[i] - box.y) / 4);
    EXPECT_EQ(rows.last[i], rows.first[i] + 9);
  }
}

struct Face {
  cv::Mat left, right, dx;
  cv::Rect box;
  OutlineRows rows;
  explicit Face(const SlantedScene& s, std::uint64_t seed = 1) {
    left = testing::draw(s, false, seed);
    right = testing::draw(s, true, seed + 1);
    cv::Sobel(left, dx, CV_16S, 1, 0, 3);
    box = testing::face_box(s);
    rows = outline_rows(cv::Mat(box.size(), CV_8U, cv::Scalar(255)), box, box, 480, {});
  }
};

TEST(OutlineMatching, BothSidesOfAFaceAreMatchedAtTheirDisparity) {
  SlantedScene s;
  s.face_u0 = 200.3;
  const Face f(s);
  const RegionStereoOptions o;
  const auto strips = match_side_strips(f.left, f.right, f.rows, f.box, 17.0, o);
  for (const SideStrip& strip : strips) {
    EXPECT_EQ(strip.disparity, 16);
    EXPECT_NEAR(strip.fine, 16.0, 0.3);
    EXPECT_GT(strip.score, 0.9);
  }
  const OutlineMatch m = match_outline(f.left, f.dx, f.right, f.rows, f.box, strips, o);
  EXPECT_GE(m.per_side[0], static_cast<int>(f.rows.size()) * 3 / 4);
  EXPECT_GE(m.per_side[1], static_cast<int>(f.rows.size()) * 3 / 4);
  for (const DisparityPoint& p : m.points) {
    EXPECT_NEAR(p.d, 16.0, 0.3);
    EXPECT_TRUE(std::abs(p.u - 199.8) < 1.0 || std::abs(p.u - 259.5) < 1.0) << p.u;
  }
}

TEST(OutlineMatching, TheSidesOfASlantedFaceGetTheirOwnStripDisparity) {
  SlantedScene s;
  s.slope = 16.0 / 60.0;
  s.offset = 14.0 - s.slope * 200.0;
  const Face f(s, 3);
  const auto strips = match_side_strips(f.left, f.right, f.rows, f.box, 22.0, {});
  EXPECT_NEAR(strips[0].disparity, 14, 1);
  EXPECT_NEAR(strips[1].disparity, 30, 1);
}

TEST(OutlineMatching, AMissingSideBorrowsItsStripsDisparity) {
  OutlineRows rows;
  rows.y = {100, 102, 104, 106};
  rows.first = rows.last = {0, 0, 0, 0};
  std::array<SideStrip, 2> strips;
  strips[1] = {20, 20.4, 260.0, 0.9};
  OutlineMatch m;
  m.per_side[0] = 8;
  for (int i = 0; i < 8; ++i) m.points.push_back({200.0, 100.0 + i, 16.0, 1.0});
  std::vector<DisparityPoint> pts = m.points;
  ASSERT_TRUE(lend_strip_disparity(m, rows, strips, RegionStereoOptions{}, pts));
  ASSERT_EQ(pts.size(), 12u);  // max(4, 8 / 4) points added
  EXPECT_EQ(pts.back().u, 260.0);
  EXPECT_EQ(pts.back().d, 20.4);
  EXPECT_GT(pts.back().v, 100.0);
  EXPECT_LT(pts.back().v, 106.0);
  strips[1].score = 0.3;  // below min_strip_score
  std::vector<DisparityPoint> none = m.points;
  EXPECT_FALSE(lend_strip_disparity(m, rows, strips, RegionStereoOptions{}, none));
  EXPECT_EQ(none.size(), 8u);
}

}  // namespace outline_matching_test
}  // namespace comap::master::landmarks
