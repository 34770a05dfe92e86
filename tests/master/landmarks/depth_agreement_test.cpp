#include "landmarks/depth_agreement.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace depth_agreement_test {

// Dense disparity 21 (3 m at fx * baseline = 63) over the frame, a door-sized box in it.
const cv::Rect kBox{240, 91, 157, 359};

bool disagrees(const cv::Mat& disparity, double plane_disparity) {
  return disagrees_with_dense_depth(disparity, kBox, DisparityPlane{0, 0, plane_disparity}, 1.5,
                                    0.2);
}

TEST(DepthAgreement, AFaceOnItsDenseDepthAgrees) {
  const cv::Mat d(480, 640, CV_32F, cv::Scalar(21.0f));
  EXPECT_FALSE(disagrees(d, 21.0));
  EXPECT_FALSE(disagrees(d, 19.0));  // within 20 %
}

TEST(DepthAgreement, APlaneFarFromTheDenseDepthDisagrees) {
  const cv::Mat d(480, 640, CV_32F, cv::Scalar(21.0f));
  EXPECT_TRUE(disagrees(d, 6.0));   // fitted 10 m away: a floor patch measured door-sized
  EXPECT_TRUE(disagrees(d, 30.0));  // nearer
}

TEST(DepthAgreement, OnlyTheMiddleOfTheBoxCounts) {
  // The outline's neighbourhood carries the neighbour's depth; the middle is the face's.
  cv::Mat d(480, 640, CV_32F, cv::Scalar(6.0f));
  d(cv::Rect(kBox.x + kBox.width / 5, kBox.y + kBox.height / 5, kBox.width * 3 / 5,
             kBox.height * 3 / 5))
      .setTo(21.0f);
  EXPECT_FALSE(disagrees(d, 21.0));
}

TEST(DepthAgreement, NothingIsSaidWithoutDenseDepthInside) {
  const cv::Mat d(480, 640, CV_32F, cv::Scalar(-1.0f));
  EXPECT_FALSE(disagrees(d, 6.0));
}

}  // namespace depth_agreement_test
}  // namespace comap::master::landmarks
