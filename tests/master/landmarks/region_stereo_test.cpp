// Per-region stereo on drawn pairs of known disparity: a uniform face on a textured wall,
// both on one plane whose disparity runs linearly across the image (a slanted wall), drawn
// with area sampling (every pixel the mean of 4 x 4 sub-pixel samples, as a sensor
// integrates), so the face's outline falls between pixel centres as in a camera.
#include "landmarks/region_stereo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "landmarks/preprocess.h"
#include "stereo_scene.h"

namespace comap::master::landmarks {
namespace region_stereo_test {

using testing::draw;
using testing::SlantedScene;

struct Matched {
  RegionStereo stereo;
  cv::Rect box;
};

Matched match(const SlantedScene& s, std::uint64_t seed = 1) {
  const cv::Mat left = draw(s, false, seed), right = draw(s, true, seed + 1);
  cv::Mat dx;
  cv::Sobel(left, dx, CV_16S, 1, 0, 3);
  const cv::Rect box = testing::face_box(s);
  const cv::Mat mask(box.size(), CV_8U, cv::Scalar(255));
  return {match_region(left, dx, right, box, mask), box};
}

TEST(RegionStereo, FrontoParallelFaceGetsItsDisparity) {
  SlantedScene s;
  s.face_u0 = 200.3;
  const Matched m = match(s);
  ASSERT_TRUE(m.stereo.ok);
  EXPECT_EQ(m.stereo.sides, 2);
  EXPECT_NEAR(m.stereo.coarse_disparity, 16.0, 0.5);
  for (double u : {200.0, 230.0, 260.0}) EXPECT_NEAR(m.stereo.plane.at(u, 240.0), 16.0, 0.1) << u;
  EXPECT_GT(m.stereo.match_score, 0.9);
}

TEST(RegionStereo, SlantedFaceKeepsItsSlope) {
  // 14 px of disparity at the face's left side, 30 px at its right (a door 2.5 m away seen
  // at 60 deg) on a faint wall: at any one shift only one of the face's sides lines up, so
  // the whole patch matches poorly; its halves match well.
  SlantedScene s;
  s.texture = 0.15;
  s.slope = 16.0 / 60.0;
  s.offset = 14.0 - s.slope * 200.0;
  const Matched m = match(s, 3);
  ASSERT_TRUE(m.stereo.ok);
  EXPECT_EQ(m.stereo.sides, 2);
  EXPECT_NEAR(m.stereo.plane.at(200.0, 240.0), 14.0, 0.15);
  EXPECT_NEAR(m.stereo.plane.at(260.0, 240.0), 30.0, 0.15);
  EXPECT_NEAR(m.stereo.plane.a, s.slope, 0.005);
}

TEST(RegionStereo, NarrowTallFaceSeenEdgeOnKeepsItsSlope) {
  // A door 2.9 m away at 75 deg: 38 px wide, its near side at disparity 27, its far side
  // at 19. Each side is matched around its own disparity (a strip along it, shared with
  // the wall), not the patch's.
  SlantedScene s;
  s.face_u0 = 128.0;
  s.face_u1 = 166.0;
  s.slope = -8.0 / 38.0;
  s.offset = 27.0 - s.slope * 128.0;
  const Matched m = match(s, 9);
  ASSERT_TRUE(m.stereo.ok);
  EXPECT_EQ(m.stereo.sides, 2);
  EXPECT_NEAR(m.stereo.plane.at(128.0, 240.0), 27.0, 0.3);
  EXPECT_NEAR(m.stereo.plane.at(166.0, 240.0), 19.0, 0.3);
}

TEST(RegionStereo, FaceAtTheLeftBorderIsStillMatched) {
  // The face starts 8 px from the border at disparity 16: the right image holds only its
  // part right of column 8 - 16 < 0... that is, its left 8 px lie outside the right image.
  SlantedScene s;
  s.face_u0 = 8.4;
  s.face_u1 = 60.4;
  const Matched m = match(s, 5);
  ASSERT_TRUE(m.stereo.ok) << m.stereo.coarse_disparity << " " << m.stereo.match_score;
  EXPECT_NEAR(m.stereo.coarse_disparity, 16.0, 0.5);
  EXPECT_NEAR(m.stereo.plane.at(m.box.x + 0.5 * m.box.width, 240.0), 16.0, 0.2);
  EXPECT_LT(m.stereo.right_inside, 1.0);
}

}  // namespace region_stereo_test
}  // namespace comap::master::landmarks
