#include "landmarks/colour_cone.h"

#include <cmath>

namespace comap::master::landmarks {

HueTable::HueTable() {
  for (int i = 0; i < 256; ++i) {
    cos[i] = static_cast<float>(std::cos(i * 2.0 * kPi / 180.0));
    sin[i] = static_cast<float>(std::sin(i * 2.0 * kPi / 180.0));
  }
}

ConeFeatures cone_features(const cv::Mat& hsv, const cv::Mat& edges, float gain,
                           float value_weight) {
  ConeFeatures f;
  f.width = hsv.cols;
  f.height = hsv.rows;
  const int w = f.width, n = f.size();
  f.a.resize(n);
  f.b.resize(n);
  f.v.resize(n);
  f.edge.resize(n);
  // Raw pointers: the byte stores to `edge` could otherwise alias the vectors' own.
  float* fa = f.a.data();
  float* fb = f.b.data();
  float* fv = f.v.data();
  std::uint8_t* edge = f.edge.data();
  const HueTable table;
  for (int y = 0; y < f.height; ++y) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
    const std::uint8_t* erow = edges.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      const float c = gain * row[x][1] * row[x][2] / 255.0f;
      fa[i] = c * table.cos[row[x][0]];
      fb[i] = c * table.sin[row[x][0]];
      fv[i] = gain * value_weight * row[x][2];
      edge[i] = erow[x] != 0;
    }
  }
  return f;
}

}  // namespace comap::master::landmarks
