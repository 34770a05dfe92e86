#include "landmarks/dense_stereo.h"

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace comap::master::landmarks {

cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const DenseStereoOptions& o) {
  if (left.empty() || left.size() != right.size() || left.type() != right.type())
    throw std::invalid_argument("compute_disparity: the images differ in size or type");
  const int s = std::max(1, o.scale);
  cv::Mat l = left, r = right;
  if (l.channels() == 3) {
    cv::cvtColor(left, l, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, r, cv::COLOR_BGR2GRAY);
  }
  if (s > 1) {
    cv::resize(l, l, cv::Size(left.cols / s, left.rows / s), 0, 0, cv::INTER_AREA);
    cv::resize(r, r, l.size(), 0, 0, cv::INTER_AREA);
  }
  const int min_d = o.min_disparity / s;
  const int nd = std::max(16, ((o.max_disparity - o.min_disparity + s - 1) / s + 15) / 16 * 16);
  const int bs = o.block_size | 1;
  const int cn = 1;
  const int pad = o.pad_left ? min_d + nd + bs : 0;
  if (pad > 0) {
    cv::copyMakeBorder(l, l, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(r, r, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  }
  auto sgbm = cv::StereoSGBM::create(
      min_d, nd, bs, 8 * cn * bs * bs, 32 * cn * bs * bs, o.disp12_max_diff, 0, o.uniqueness,
      o.speckle_window, o.speckle_range,
      o.three_way ? cv::StereoSGBM::MODE_SGBM_3WAY : cv::StereoSGBM::MODE_SGBM);
  cv::Mat d16;
  sgbm->compute(l, r, d16);
  if (pad > 0) d16 = d16(cv::Rect(pad, 0, d16.cols - pad, d16.rows));
  cv::Mat d;
  d16.convertTo(d, CV_32F, s / 16.0);  // fixed point 4 bits, back to full-size pixels
  // Invalid pixels are (min_d - 1) * 16: make them negative whatever min_d.
  d.setTo(-1.0f, d16 < (min_d * 16));
  if (s > 1) cv::resize(d, d, left.size(), 0, 0, cv::INTER_NEAREST);
  return d;
}

double median_disparity(const cv::Mat& disp, const cv::Rect& r_in) {
  const cv::Rect r = r_in & cv::Rect(0, 0, disp.cols, disp.rows);
  if (r.area() <= 0) return -1;
  std::vector<float> v;
  v.reserve(static_cast<std::size_t>(r.area()));
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* row = disp.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x)
      if (row[x] > 0) v.push_back(row[x]);
  }
  if (v.size() < static_cast<std::size_t>(std::max(10, r.area() / 4))) return -1;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double share_within(const cv::Mat& disparity, const cv::Mat& gt, double tolerance,
                    double* density) {
  CV_Assert(disparity.size() == gt.size() && disparity.type() == CV_32F);
  cv::Mat g;
  gt.convertTo(g, CV_32F);
  std::size_t known = 0, valid = 0, good = 0;
  for (int y = 0; y < g.rows; ++y) {
    const float* gr = g.ptr<float>(y);
    const float* dr = disparity.ptr<float>(y);
    for (int x = 0; x < g.cols; ++x) {
      if (!(gr[x] > 0)) continue;
      ++known;
      if (!(dr[x] >= 0)) continue;
      ++valid;
      if (std::abs(dr[x] - gr[x]) <= tolerance) ++good;
    }
  }
  if (density) *density = known ? static_cast<double>(valid) / known : 0.0;
  return known ? static_cast<double>(good) / known : 0.0;
}

}  // namespace comap::master::landmarks
