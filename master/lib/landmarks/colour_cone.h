#pragma once
// HSV as a cone, the colour space of the region growing: a pixel's chroma C = S * V / 255
// and hue H give the chroma vector (C cos H, C sin H), beside it the value V weighted
// against that vector. Hues close to 0 and 360 degrees are then close, and greys (small C)
// are close whatever their hue, which the HSV cylinder gets wrong. Euclidean distances in
// this space are the level-1 and edge-assignment colour distances.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "geometry/angles.h"

namespace comap::master::landmarks {

using geometry::kPi;

// cos and sin of an OpenCV hue byte (0..179, steps of 2 degrees; 256 entries for any byte).
struct HueTable {
  float cos[256], sin[256];
  HueTable();
};

// The cone features of an image at region scale, one entry per pixel in row-major order.
struct ConeFeatures {
  int width = 0, height = 0;
  std::vector<float> a, b;         // chroma vector, times the exposure gain
  std::vector<float> v;            // value, times the gain and the value weight
  std::vector<std::uint8_t> edge;  // 1: an edge pixel (no region grows through it)
  int size() const { return width * height; }
  // Squared colour distance between pixels i and j.
  float distance2(int i, int j) const {
    const float da = a[i] - a[j], db = b[i] - b[j], dv = v[i] - v[j];
    return da * da + db * db + dv * dv;
  }
};

// `hsv` is CV_8UC3 (OpenCV HSV), `edges` CV_8U of the same size (non-zero: edge). The gain
// (a dark frame's exposure gain) scales every feature so that distances are comparable
// between day and night.
ConeFeatures cone_features(const cv::Mat& hsv, const cv::Mat& edges, float gain,
                           float value_weight);

}  // namespace comap::master::landmarks
