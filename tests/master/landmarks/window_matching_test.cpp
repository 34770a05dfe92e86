#include "landmarks/window_matching.h"

#include <gtest/gtest.h>

#include "stereo_scene.h"

namespace comap::master::landmarks {
namespace window_matching_test {

using testing::SlantedScene;

// A textured wall at disparity 16.4 (the face moved out of the way).
struct Pair {
  SlantedScene scene;
  cv::Mat left, right;
  Pair() {
    scene.offset = 16.4;
    scene.face_u0 = scene.face_u1 = -100.0;
    left = testing::draw(scene, false, 1);
    right = testing::draw(scene, true, 2);
  }
};

const Pair& pair() {
  static const Pair p;
  return p;
}

TEST(WindowMatching, ParabolaOffsetFindsThePeak) {
  EXPECT_DOUBLE_EQ(parabola_offset(1.0, 2.0, 1.0), 0.0);
  EXPECT_NEAR(parabola_offset(1.5, 2.0, 1.0), -1.0 / 6.0, 1e-12);  // towards the left sample
  EXPECT_DOUBLE_EQ(parabola_offset(1.0, 1.0, 1.0), 0.0);           // flat: no peak
  EXPECT_DOUBLE_EQ(parabola_offset(3.0, 0.1, 0.0), 0.5);           // clamped
}

TEST(WindowMatching, ZnccIsOneForAWindowAndItselfAndZeroWhenFlat) {
  const Pair& p = pair();
  EXPECT_NEAR(zncc(p.left, p.left, 100, 110, 300, 320, 0), 1.0, 1e-12);
  const cv::Mat flat(480, 640, CV_8U, cv::Scalar(90));
  EXPECT_EQ(zncc(p.left, flat, 100, 110, 300, 320, 16), 0.0);
}

TEST(WindowMatching, BestDisparityAndItsRefinementFindTheShift) {
  const Pair& p = pair();
  const DisparityMatch m = best_disparity(p.left, p.right, 200, 206, 300, 314, 10, 22);
  EXPECT_EQ(m.disparity, 16);
  EXPECT_GT(m.score, 0.9);
  const double d = refine_disparity(p.left, p.right, 200, 206, 300, 314, m.disparity);
  EXPECT_NEAR(d, 16.4, 0.15);
}

TEST(WindowMatching, DisparitiesOutsideTheRightImageAreNotTried) {
  const Pair& p = pair();
  // Window at columns 5..15: a disparity above 3 would leave the right image.
  const DisparityMatch m = best_disparity(p.left, p.right, 200, 206, 5, 15, 10, 22);
  EXPECT_EQ(m.disparity, -1);
  EXPECT_GT(best_disparity(p.left, p.right, 200, 206, 5, 15, 0, 3).disparity, 0);
}

}  // namespace window_matching_test
}  // namespace comap::master::landmarks
