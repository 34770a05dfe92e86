// Per-region stereo on drawn pairs of known disparity: a uniform face on a textured wall,
// both on one plane whose disparity runs linearly across the image (a slanted wall), drawn
// with area sampling (every pixel the mean of 4 x 4 sub-pixel samples, as a sensor
// integrates), so the face's outline falls between pixel centres as in a camera.
#include "landmarks/region_stereo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "landmarks/preprocess.h"

namespace comap::master::landmarks {
namespace {

// Disparity d(u) = slope * u + offset over the whole image; the face spans [face_u0, face_u1)
// in the left image (continuous coordinates, pixel c covers c - 0.5 .. c + 0.5) and rows
// [face_v0, face_v1).
struct SlantedScene {
  double slope = 0.0, offset = 16.0;
  double face_u0 = 200.0, face_u1 = 260.0;
  int face_v0 = 100, face_v1 = 380;
  double texture = 1.0;  // of the wall's texture contrast
};

// Grey level of the wall's texture or the face at left-image abscissa u (continuous).
double scene_grey(const SlantedScene& s, double u, double v) {
  if (u >= s.face_u0 && u < s.face_u1 && v >= s.face_v0 - 0.5 && v < s.face_v1 - 0.5) return 60.0;
  return 170.0 + s.texture * (25.0 * std::sin(0.9 * u) * std::cos(0.37 * v) +
                              15.0 * std::sin(0.23 * u + 1.3));
}

// Left (right = false) or right image. A right pixel at x_r sees the left abscissa u with
// u - d(u) = x_r, i.e. u = (x_r + offset) / (1 - slope).
cv::Mat draw(const SlantedScene& s, bool right, std::uint64_t seed) {
  cv::Mat img(480, 640, CV_8U);
  cv::RNG rng(seed);
  const int n = 4;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      double sum = 0;
      for (int sy = 0; sy < n; ++sy)
        for (int sx = 0; sx < n; ++sx) {
          const double x = c - 0.5 + (sx + 0.5) / n, y = r - 0.5 + (sy + 0.5) / n;
          const double u = right ? (x + s.offset) / (1.0 - s.slope) : x;
          sum += scene_grey(s, u, y);
        }
      img.at<std::uint8_t>(r, c) =
          cv::saturate_cast<std::uint8_t>(sum / (n * n) + rng.gaussian(2.0));
    }
  return img;
}

struct Matched {
  RegionStereo stereo;
  cv::Rect box;
};

Matched match(const SlantedScene& s, std::uint64_t seed = 1) {
  const cv::Mat left = draw(s, false, seed), right = draw(s, true, seed + 1);
  cv::Mat dx;
  cv::Sobel(left, dx, CV_16S, 1, 0, 3);
  // The face's pixels: centres inside it.
  const int c0 = static_cast<int>(std::ceil(s.face_u0 - 0.5 + 1e-9));
  const int c1 = static_cast<int>(std::ceil(s.face_u1 - 0.5 - 1e-9));  // one past the last
  const cv::Rect box(c0, s.face_v0, c1 - c0, s.face_v1 - s.face_v0);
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

}  // namespace
}  // namespace comap::master::landmarks
