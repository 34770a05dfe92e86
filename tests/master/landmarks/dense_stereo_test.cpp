#include "landmarks/dense_stereo.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace dense_stereo_test {

TEST(DenseStereo, MedianDisparityOfTheValidPixels) {
  cv::Mat d(20, 20, CV_32F, cv::Scalar(-1.0f));
  d(cv::Rect(0, 0, 10, 20)).setTo(12.0f);
  d(cv::Rect(10, 0, 4, 20)).setTo(30.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(median_disparity(d, cv::Rect(0, 0, 20, 20))), 12.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(median_disparity(d, cv::Rect(8, 0, 12, 20))), 30.0f);
  // Fewer than a quarter valid, or nothing inside the image: no median.
  EXPECT_EQ(median_disparity(d, cv::Rect(13, 0, 7, 20)), -1.0);
  EXPECT_EQ(median_disparity(d, cv::Rect(30, 30, 5, 5)), -1.0);
  // Clipped to the image.
  EXPECT_FLOAT_EQ(static_cast<float>(median_disparity(d, cv::Rect(-10, -10, 15, 15))), 12.0f);
}

}  // namespace dense_stereo_test
}  // namespace comap::master::landmarks
