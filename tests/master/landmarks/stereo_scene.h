#pragma once
// Drawn stereo pairs of known disparity for the region stereo tests: a uniform face on a
// textured wall, both on one plane whose disparity runs linearly across the image (a
// slanted wall), drawn with area sampling (every pixel the mean of 4 x 4 sub-pixel samples,
// as a sensor integrates), so the face's outline falls between pixel centres as in a
// camera.
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

namespace comap::master::landmarks::testing {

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
inline double scene_grey(const SlantedScene& s, double u, double v) {
  if (u >= s.face_u0 && u < s.face_u1 && v >= s.face_v0 - 0.5 && v < s.face_v1 - 0.5) return 60.0;
  return 170.0 + s.texture * (25.0 * std::sin(0.9 * u) * std::cos(0.37 * v) +
                              15.0 * std::sin(0.23 * u + 1.3));
}

// Left (right = false) or right image. A right pixel at x_r sees the left abscissa u with
// u - d(u) = x_r, i.e. u = (x_r + offset) / (1 - slope).
inline cv::Mat draw(const SlantedScene& s, bool right, std::uint64_t seed) {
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

// The box of the face's pixels in the left image (their centres inside it).
inline cv::Rect face_box(const SlantedScene& s) {
  const int c0 = static_cast<int>(std::ceil(s.face_u0 - 0.5 + 1e-9));
  const int c1 = static_cast<int>(std::ceil(s.face_u1 - 0.5 - 1e-9));  // one past the last
  return cv::Rect(c0, s.face_v0, c1 - c0, s.face_v1 - s.face_v0);
}

}  // namespace comap::master::landmarks::testing
