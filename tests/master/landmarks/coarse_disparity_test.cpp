#include "landmarks/coarse_disparity.h"

#include <gtest/gtest.h>

#include "stereo_scene.h"

namespace comap::master::landmarks {
namespace coarse_disparity_test {

using testing::SlantedScene;

CoarseMatch coarse(const SlantedScene& s, std::uint64_t seed) {
  const cv::Mat left = testing::draw(s, false, seed), right = testing::draw(s, true, seed + 1);
  return coarse_disparity(left, right, testing::face_box(s), RegionStereoOptions{});
}

TEST(CoarseDisparity, AFrontoParallelFaceMatchesAsAWhole) {
  SlantedScene s;
  s.offset = 21.3;
  const CoarseMatch m = coarse(s, 1);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.disparity, 21.3, 0.5);
  EXPECT_GT(m.score, 0.9);
}

TEST(CoarseDisparity, ASlantedFaceMatchesByItsHalves) {
  // 14 px of disparity at the face's left side, 30 px at its right, on a faint wall: the
  // whole patch matches poorly, its halves well (at about 18 and 26).
  SlantedScene s;
  s.texture = 0.15;
  s.slope = 16.0 / 60.0;
  s.offset = 14.0 - s.slope * 200.0;
  const cv::Mat left = testing::draw(s, false, 3), right = testing::draw(s, true, 4);
  const cv::Rect box = testing::face_box(s);
  const RegionStereoOptions o;
  const cv::Rect patch(box.x - 4, box.y - 4, box.width + 8, box.height + 8);
  EXPECT_LT(match_patch(left, right, patch, o).score, o.min_match_score);
  const CoarseMatch m = coarse_disparity(left, right, box, o);
  ASSERT_TRUE(m.ok);
  EXPECT_GE(m.score, o.min_match_score);
  EXPECT_NEAR(m.disparity, 22.0, 1.5);
}

TEST(CoarseDisparity, APatchAtTheLeftBorderIsCroppedToBeSearched) {
  SlantedScene s;
  s.face_u0 = 8.4;
  s.face_u1 = 60.4;
  const CoarseMatch m = coarse(s, 5);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.disparity, 16.0, 0.5);
}

TEST(CoarseDisparity, RightInsideIsTheShareOfTheBoxInTheRightImage) {
  EXPECT_DOUBLE_EQ(right_inside(cv::Rect(100, 0, 50, 10), 20.0, 640), 1.0);
  EXPECT_DOUBLE_EQ(right_inside(cv::Rect(10, 0, 40, 10), 20.0, 640), 0.75);
  EXPECT_DOUBLE_EQ(right_inside(cv::Rect(0, 0, 10, 10), 30.0, 640), 0.0);
}

}  // namespace coarse_disparity_test
}  // namespace comap::master::landmarks
