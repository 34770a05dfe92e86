#include "landmarks/mask_quad.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace comap::master::landmarks {

namespace {

// x = m y + q through points (y, x), robust (two trimming passes).
struct Line {
  double m = 0.0, q = 0.0;
  bool ok = false;
  double off = 0.0;  // share of the points farther than 3.5 px from the line
};
Line fit_line(const std::vector<cv::Point2d>& pts) {
  Line l;
  if (pts.size() < 3) return l;
  std::vector<double> w(pts.size(), 1.0);
  for (int it = 0; it < 3; ++it) {
    double sw = 0, sy = 0, sx = 0, syy = 0, sxy = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      sw += w[i];
      sy += w[i] * pts[i].x;
      sx += w[i] * pts[i].y;
      syy += w[i] * pts[i].x * pts[i].x;
      sxy += w[i] * pts[i].x * pts[i].y;
    }
    const double den = sw * syy - sy * sy;
    if (sw < 2 || std::abs(den) < 1e-9) return l;
    l.m = (sw * sxy - sy * sx) / den;
    l.q = (sx - l.m * sy) / sw;
    l.ok = true;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double r = std::abs(pts[i].y - (l.m * pts[i].x + l.q));
      w[i] = r < 1.5 ? 1.0 : (r < 4.0 ? 1.5 / r : 0.0);
    }
  }
  int off = 0;
  for (const auto& p : pts)
    if (std::abs(p.y - (l.m * p.x + l.q)) > 3.5) ++off;
  l.off = static_cast<double>(off) / static_cast<double>(pts.size());
  return l;
}

// Intersection of a "vertical" line x = mv y + qv and a "horizontal" one y = mh x + qh.
cv::Point2f intersect(const Line& v, const Line& h) {
  const double den = 1.0 - v.m * h.m;
  const double x = (v.m * h.q + v.q) / den;
  const double y = h.m * x + h.q;
  return {static_cast<float>(x), static_cast<float>(y)};
}

}  // namespace

std::array<cv::Point2f, 4> mask_quad(const cv::Mat& mask, const cv::Point& origin,
                                     std::array<double, 4>* off_line) {
  if (off_line) off_line->fill(1.0);
  std::vector<cv::Point2d> left, right, top, bottom;  // (along, across) pairs
  const int rows = mask.rows, cols = mask.cols;
  int y0 = rows, y1 = -1, x0 = cols, x1 = -1;
  for (int y = 0; y < rows; ++y) {
    const std::uint8_t* r = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < cols; ++x)
      if (r[x]) {
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
      }
  }
  std::array<cv::Point2f, 4> q{};
  if (y1 < 0) return q;
  const int h = y1 - y0 + 1, w = x1 - x0 + 1;
  for (int y = y0 + h / 8; y <= y1 - h / 8; ++y) {
    const std::uint8_t* r = mask.ptr<std::uint8_t>(y);
    int first = -1, last = -1;
    for (int x = x0; x <= x1; ++x)
      if (r[x]) {
        if (first < 0) first = x;
        last = x;
      }
    if (first < 0) continue;
    left.emplace_back(y, first - 0.5);
    right.emplace_back(y, last + 0.5);
  }
  for (int x = x0 + w / 8; x <= x1 - w / 8; ++x) {
    int first = -1, last = -1;
    for (int y = y0; y <= y1; ++y)
      if (mask.at<std::uint8_t>(y, x)) {
        if (first < 0) first = y;
        last = y;
      }
    if (first < 0) continue;
    top.emplace_back(x, first - 0.5);
    bottom.emplace_back(x, last + 0.5);
  }
  const Line L = fit_line(left), R = fit_line(right), T = fit_line(top), B = fit_line(bottom);
  if (off_line) *off_line = {L.off, R.off, T.off, B.off};
  if (!(L.ok && R.ok && T.ok && B.ok)) {
    q = {cv::Point2f(x0 - 0.5f, y0 - 0.5f), cv::Point2f(x1 + 0.5f, y0 - 0.5f),
         cv::Point2f(x1 + 0.5f, y1 + 0.5f), cv::Point2f(x0 - 0.5f, y1 + 0.5f)};
  } else {
    q = {intersect(L, T), intersect(R, T), intersect(R, B), intersect(L, B)};
  }
  for (auto& p : q) p += cv::Point2f(static_cast<float>(origin.x), static_cast<float>(origin.y));
  return q;
}

}  // namespace comap::master::landmarks
