#include "landmarks/outline_matching.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "landmarks/window_matching.h"

namespace comap::master::landmarks {

OutlineRows outline_rows(const cv::Mat& mask, const cv::Rect& box_in, const cv::Rect& box,
                         int image_height, const RegionStereoOptions& o) {
  OutlineRows rows;
  const int y_begin = box.y + std::max(o.half_rows, static_cast<int>(0.05 * box.height));
  const int y_end =
      box.y + box.height - std::max(o.half_rows + 1, static_cast<int>(0.05 * box.height));
  for (int y = y_begin; y < y_end; y += o.row_step) {
    if (y - o.half_rows < 0 || y + o.half_rows >= image_height) continue;
    const std::uint8_t* mrow = mask.ptr<std::uint8_t>(y - box_in.y);
    int first = -1, last = -1;
    for (int x = 0; x < mask.cols; ++x)
      if (mrow[x]) {
        if (first < 0) first = x;
        last = x;
      }
    if (first < 0) continue;
    rows.y.push_back(y);
    rows.first.push_back(box_in.x + first);
    rows.last.push_back(box_in.x + last);
  }
  return rows;
}

std::array<SideStrip, 2> match_side_strips(const cv::Mat& left_grey, const cv::Mat& right_grey,
                                           const OutlineRows& rows, const cv::Rect& box, double d0,
                                           const RegionStereoOptions& o) {
  const cv::Rect image(0, 0, left_grey.cols, left_grey.rows);
  std::array<SideStrip, 2> strips;
  for (int side = 0; side < 2; ++side) {
    SideStrip& s = strips[side];
    std::vector<int> xs = side == 0 ? rows.first : rows.last;
    std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 2), xs.end());
    const int xm = xs[xs.size() / 2];
    const int half = 10, range = 15;
    const cv::Rect strip =
        cv::Rect(xm - half, rows.y.front(), 2 * half + 1, rows.y.back() - rows.y.front() + 1) &
        image;
    s.disparity = static_cast<int>(std::lround(d0));
    const int lo = std::max(static_cast<int>(o.min_disparity), s.disparity - range);
    const int hi = std::min(static_cast<int>(o.max_disparity), s.disparity + range);
    const int bx0 = strip.x - hi, bx1 = strip.x + strip.width - lo;
    // A narrow but tall region is a face seen edge-on (an oblique door), whose sides lie at
    // very different depths, each shared with its wall: it keeps its strips.
    if (box.width < 4 * half && box.height < 5 * box.width) continue;
    if (strip.width < 2 * half || bx0 < 0 || bx1 > image.width || hi <= lo) continue;
    cv::Mat result;
    cv::matchTemplate(right_grey(cv::Rect(bx0, strip.y, bx1 - bx0, strip.height)), left_grey(strip),
                      result, cv::TM_CCOEFF_NORMED);
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(result, nullptr, &best, nullptr, &at);
    if (best >= o.min_match_score) {
      s.disparity = strip.x - (bx0 + at.x);
      double pos = at.x;
      if (at.x > 0 && at.x + 1 < result.cols)
        pos += parabola_offset(result.at<float>(0, at.x - 1), result.at<float>(0, at.x),
                               result.at<float>(0, at.x + 1));
      s.fine = strip.x - (bx0 + pos);
      s.u = xm;
      s.score = best;
    }
  }
  return strips;
}

namespace {

// The strongest |dx| of a row from `lo` to `hi` (within the image's inner columns), or -1.
int strongest_edge(const short* dxr, int lo, int hi, int width, int* strength) {
  int xe = -1, best = 0;
  for (int x = std::max(1, lo); x <= std::min(width - 2, hi); ++x)
    if (std::abs(dxr[x]) > best) {
      best = std::abs(dxr[x]);
      xe = x;
    }
  *strength = best;
  return xe;
}

}  // namespace

OutlineMatch match_outline(const cv::Mat& left_grey, const cv::Mat& left_dx,
                           const cv::Mat& right_grey, const OutlineRows& rows, const cv::Rect& box,
                           const std::array<SideStrip, 2>& strips, const RegionStereoOptions& o) {
  const int width = left_grey.cols;
  OutlineMatch out;
  for (std::size_t ri = 0; ri < rows.size(); ++ri) {
    const int y = rows.y[ri];
    const short* dxr = left_dx.ptr<short>(y);
    for (int side = 0; side < 2; ++side) {
      const int xb = side == 0 ? rows.first[ri] : rows.last[ri];
      // The outline may hold a pixel or two of the neighbour, and a frame around the face
      // may carry the stronger edge (at the same depth): the strongest edge from a few
      // pixels inside to a tenth of the width outside.
      const int out_px = std::max(2, box.width / 10);
      const int lo = side == 0 ? xb - out_px : xb - 5, hi = side == 0 ? xb + 5 : xb + out_px;
      int strength = 0;
      const int xe = strongest_edge(dxr, lo, hi, width, &strength);
      if (xe < 0 || strength < o.min_edge_gradient) continue;
      const int x0 = side == 0 ? xe - o.outside_cols : xe - o.inside_cols;
      const int x1 = side == 0 ? xe + o.inside_cols : xe + o.outside_cols;
      if (x0 < 0 || x1 >= width) continue;
      const int di0 = strips[side].disparity;
      const DisparityMatch m =
          best_disparity(left_grey, right_grey, y - o.half_rows, y + o.half_rows, x0, x1,
                         di0 - o.search, di0 + o.search);
      if (m.disparity < 0 || m.score < o.min_edge_score) continue;
      const double d = refine_disparity(left_grey, right_grey, y - o.half_rows, y + o.half_rows, x0,
                                        x1, static_cast<double>(m.disparity));
      // Sub-pixel position of the edge itself (the gradient peak) for the plane's u.
      double u = xe;
      if (xe > 0 && xe + 1 < width)
        u += parabola_offset(std::abs(dxr[xe - 1]), std::abs(dxr[xe]), std::abs(dxr[xe + 1]));
      out.points.push_back({u, static_cast<double>(y), d, 1.0});
      ++out.per_side[side];
    }
  }
  return out;
}

bool lend_strip_disparity(const OutlineMatch& match, const OutlineRows& rows,
                          const std::array<SideStrip, 2>& strips, const RegionStereoOptions& o,
                          std::vector<DisparityPoint>& points) {
  const int missing = match.per_side[0] >= kMinSidePoints ? 1 : 0;
  if (strips[missing].score < o.min_strip_score) return false;
  const int n = std::max(4, static_cast<int>(points.size()) / 4);
  for (int k = 0; k < n; ++k) {
    const double v = rows.y.front() + (rows.y.back() - rows.y.front()) * (k + 0.5) / n;
    points.push_back({strips[missing].u, v, strips[missing].fine, 1.0});
  }
  return true;
}

}  // namespace comap::master::landmarks
