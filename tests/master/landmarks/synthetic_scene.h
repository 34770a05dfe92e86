#pragma once
// Drawn test scenes of known answer for the landmark stages: a plaster wall over a carpet,
// a door (leaf, frame on three sides, handle, optional soft highlight stripe), optional
// distractors. Right images are drawn with every x shifted by the disparity (one
// fronto-parallel depth for the whole scene).
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace comap::master::landmarks::testing {

struct DrawnDoor {
  cv::Rect leaf{250, 110, 120, 270};  // inclusive pixel box of the leaf
  cv::Scalar leaf_bgr{170, 70, 30};   // blue door
  cv::Scalar frame_bgr{240, 240, 240};
  int frame_px = 12;
  bool highlight = true;
  double highlight_gain = 45.0;  // added to all channels at the stripe's centre
  cv::Rect handle;               // empty: a 14 x 5 bar near the right edge at 52 % height
};

struct DrawnScene {
  int width = 640, height = 480;
  int floor_row = 380;  // carpet below
  std::vector<DrawnDoor> doors{DrawnDoor{}};
  std::vector<cv::Rect> red_boxes;   // filled red rectangles (extinguisher, bin)
  std::vector<cv::Rect> grey_boxes;  // filled grey rectangles (a cabinet or a wide box)
  double noise_sigma = 2.0;
  double brightness = 1.0;  // night < 1
};

// The true corners (TL, TR, BR, BL) of a drawn leaf: pixel edges lie half a pixel out.
inline std::vector<cv::Point2f> leaf_corners(const cv::Rect& r, double shift = 0.0) {
  const float x0 = static_cast<float>(r.x - 0.5 - shift), y0 = static_cast<float>(r.y - 0.5);
  const float x1 = static_cast<float>(r.x + r.width - 0.5 - shift);
  const float y1 = static_cast<float>(r.y + r.height - 0.5);
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

inline cv::Mat draw_scene(const DrawnScene& s, int shift = 0, std::uint64_t seed = 1) {
  cv::Mat img(s.height, s.width, CV_32FC3, cv::Scalar(225, 232, 235));  // plaster (BGR)
  img(cv::Rect(0, s.floor_row, s.width, s.height - s.floor_row)) = cv::Scalar(95, 85, 80);
  auto sh = [&](cv::Rect r) { return cv::Rect(r.x - shift, r.y, r.width, r.height); };
  for (const DrawnDoor& d : s.doors) {
    const cv::Rect leaf = sh(d.leaf);
    const cv::Rect frame(leaf.x - d.frame_px, leaf.y - d.frame_px, leaf.width + 2 * d.frame_px,
                         leaf.height + d.frame_px);
    cv::rectangle(img, frame, d.frame_bgr, cv::FILLED);
    cv::rectangle(img, leaf, d.leaf_bgr, cv::FILLED);
    // Handle: a small steel bar near the right edge at 52% of the height.
    const int hy = leaf.y + static_cast<int>(leaf.height * 0.48);
    const cv::Rect handle =
        d.handle.empty() ? cv::Rect(leaf.x + leaf.width - 22, hy, 14, 5) : sh(d.handle);
    cv::rectangle(img, handle, cv::Scalar(205, 200, 200), cv::FILLED);
    if (d.highlight) {
      // A reflection: a vertical stripe whose gain falls off over a few pixels.
      const int cx = leaf.x + leaf.width / 3;
      for (int y = leaf.y; y < leaf.y + leaf.height; ++y)
        for (int x = leaf.x; x < leaf.x + leaf.width; ++x) {
          const double t = std::abs(x - cx) / 7.0;
          const double gain = d.highlight_gain * (t < 1 ? 1.0 : std::exp(-(t - 1) * (t - 1) * 4));
          cv::Vec3f& p = img.at<cv::Vec3f>(y, x);
          for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(p[c] + gain);
        }
    }
  }
  for (const cv::Rect& r : s.red_boxes)
    cv::rectangle(img, sh(r), cv::Scalar(25, 25, 200), cv::FILLED);
  for (const cv::Rect& r : s.grey_boxes)
    cv::rectangle(img, sh(r), cv::Scalar(140, 135, 130), cv::FILLED);
  img *= s.brightness;
  cv::Mat noise(img.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, s.noise_sigma);
  img += noise;
  cv::Mat out;
  img.convertTo(out, CV_8UC3);
  return out;
}

}  // namespace comap::master::landmarks::testing
