#include "landmarks/region_colour.h"

namespace comap::master::landmarks {

std::vector<RegionColour> region_colours(const cv::Mat& hsv, const cv::Mat& bgr,
                                         const std::vector<std::uint8_t>& edge, UnionFind& forest) {
  const int w = hsv.cols, h = hsv.rows;
  const HueTable table;
  std::vector<RegionColour> colours(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const cv::Vec3b* hrow = hsv.ptr<cv::Vec3b>(y);
    const cv::Vec3b* brow = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      if (edge[i]) continue;
      RegionColour& st = colours[forest.find(i)];
      st.n += 1;
      const float c = hrow[x][1] * hrow[x][2] / 255.0f;
      st.ca += c * table.cos[hrow[x][0]];
      st.cb += c * table.sin[hrow[x][0]];
      st.s += hrow[x][1];
      st.v += hrow[x][2];
      st.b += brow[x][0];
      st.g += brow[x][1];
      st.r += brow[x][2];
    }
  }
  return colours;
}

}  // namespace comap::master::landmarks
