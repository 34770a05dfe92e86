#include "landmarks/sojka_corners.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "synthetic_scene.h"

namespace comap::master::landmarks {
namespace sojka_corners_test {

using testing::draw_scene;
using testing::DrawnScene;
using testing::leaf_corners;

double nearest(const std::vector<Corner>& found, cv::Point2f p) {
  double best = 1e9;
  for (const Corner& c : found) best = std::min(best, cv::norm(c.position - p));
  return best;
}

cv::Mat grey_of(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

TEST(SojkaCorners, FindsTheDrawnDoorCornersWithinOnePixelAndAHalf) {
  DrawnScene scene;
  const cv::Mat grey = grey_of(draw_scene(scene));
  const cv::Rect leaf = scene.doors[0].leaf;
  const cv::Rect roi(leaf.x - 6, leaf.y - 6, leaf.width + 12, leaf.height + 12);
  cv::Mat mask(roi.size(), CV_8U, cv::Scalar(0));
  mask(cv::Rect(3, 3, roi.width - 6, roi.height - 6)) = 255;  // the leaf dilated by 3 px
  const auto truth = leaf_corners(leaf);
  for (CornerMethod m : {CornerMethod::sojka, CornerMethod::shi_tomasi, CornerMethod::harris}) {
    const auto found = detect_corners(m, grey, roi, mask);
    ASSERT_FALSE(found.empty()) << to_string(m);
    for (const auto& t : truth) {
      const double e = nearest(found, t);
      if (m == CornerMethod::sojka)
        EXPECT_LT(e, 1.5) << to_string(m) << " at " << t;
      else
        EXPECT_LT(e, 3.0) << to_string(m) << " at " << t;
    }
  }
}

TEST(SojkaCorners, SubPixelPositionOfAnAntiAliasedCorner) {
  // A dark quadrilateral drawn 8x larger and reduced: its corners lie between pixels.
  const int k = 8;
  cv::Mat big(120 * k, 160 * k, CV_8U, cv::Scalar(200));
  const std::vector<cv::Point2f> corners = {
      {40.3f, 30.6f}, {121.7f, 33.2f}, {118.4f, 95.9f}, {43.1f, 90.45f}};
  std::vector<cv::Point> poly;
  for (const auto& c : corners)
    poly.emplace_back(static_cast<int>((c.x + 0.5f) * k), static_cast<int>((c.y + 0.5f) * k));
  cv::fillConvexPoly(big, poly, cv::Scalar(60));
  cv::Mat small;
  cv::resize(big, small, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
  cv::Mat noise(small.size(), CV_16S);
  cv::randn(noise, 0, 2);
  cv::Mat noisy;
  small.convertTo(noisy, CV_16S);
  noisy += noise;
  noisy.convertTo(small, CV_8U);
  const auto found =
      detect_corners(CornerMethod::sojka, small, cv::Rect(0, 0, 160, 120), cv::Mat());
  for (const auto& c : corners) EXPECT_LT(nearest(found, c), 0.6) << c;
  // Points in the middle of an edge are not corners.
  for (const Corner& c : found) {
    bool near_corner = false;
    for (const auto& t : corners) near_corner |= cv::norm(c.position - t) < 3.0;
    EXPECT_TRUE(near_corner) << c.position;
  }
}

TEST(SojkaCorners, MeasureSeparatesCornerEdgeAndFlat) {
  cv::Mat img(60, 60, CV_32F, cv::Scalar(50));
  img(cv::Rect(30, 30, 30, 30)) = 200.0f;
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  cv::Mat gx, gy;
  cv::Sobel(img, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(img, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  const SojkaOptions o;
  const auto corner = sojka_measure(gx, gy, {29.5f, 29.5f}, o);
  const auto edge = sojka_measure(gx, gy, {29.5f, 45.0f}, o);
  const auto flat = sojka_measure(gx, gy, {10.0f, 10.0f}, o);
  // A right angle; the smoothed gradient turns gradually around the tip, so 2 sigma_phi
  // falls somewhat short of pi / 2.
  EXPECT_GT(corner.angle, 0.9);
  EXPECT_LT(corner.angle, 1.7);
  EXPECT_LT(edge.angle, 0.1);
  EXPECT_GT(edge.apparentness, o.min_apparentness);
  EXPECT_EQ(flat.apparentness, 0.0);
  EXPECT_GT(corner.response, 20 * edge.response);
}

}  // namespace sojka_corners_test
}  // namespace comap::master::landmarks
