#include "landmarks/landmark_corners.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace landmark_corners_test {

// A dark rectangle on a light grey image, its region's mask as the extractor keeps it.
struct Drawn {
  cv::Mat grey = cv::Mat(240, 320, CV_8U, cv::Scalar(200));
  DetectedLandmark lm;
  explicit Drawn(const cv::Rect& rect) {
    grey(rect).setTo(60);
    cv::RNG rng(4);
    cv::Mat noise(grey.size(), CV_8U);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 3);
    grey += noise;
    lm.box_left = rect;
    lm.mask_roi = cv::Rect(rect.x - 6, rect.y - 6, rect.width + 12, rect.height + 12) &
                  cv::Rect(0, 0, grey.cols, grey.rows);
    lm.mask = cv::Mat(lm.mask_roi.size(), CV_8U, cv::Scalar(0));
    lm.mask(rect - lm.mask_roi.tl()).setTo(255);
  }
};

TEST(LandmarkCorners, TheDetectorsCornersReplaceTheQuadrilaterals) {
  const Drawn d(cv::Rect(100, 40, 80, 150));
  std::array<bool, 4> found{};
  const auto c = landmark_corners(d.grey, d.lm, CornerMethod::sojka, {}, &found);
  const cv::Point2f truth[4] = {{99.5f, 39.5f}, {179.5f, 39.5f}, {179.5f, 189.5f}, {99.5f, 189.5f}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(found[i]) << i;
    EXPECT_LT(cv::norm(c[i] - truth[i]), 1.0) << i << " " << c[i];
  }
}

TEST(LandmarkCorners, ACornerOnTheImageBorderIsTheBorders) {
  const Drawn d(cv::Rect(0, 40, 80, 150));  // cut by the left border
  std::array<bool, 4> found{};
  const auto c = landmark_corners(d.grey, d.lm, CornerMethod::sojka, {}, &found);
  EXPECT_FALSE(found[0]);
  EXPECT_FALSE(found[3]);
  EXPECT_TRUE(found[1]);
  EXPECT_TRUE(found[2]);
  EXPECT_NEAR(c[0].x, -0.5f, 1e-3);  // the mask's own edge, on the border
}

}  // namespace landmark_corners_test
}  // namespace comap::master::landmarks
