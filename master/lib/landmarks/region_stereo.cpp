#include "landmarks/region_stereo.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace comap::master::landmarks {

namespace {

// Sub-pixel offset of a parabola through three samples (-1, 0, 1), in [-0.5, 0.5].
double parabola(double l, double c, double r) {
  const double den = l - 2.0 * c + r;
  if (std::abs(den) < 1e-12) return 0.0;
  return std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
}

// Linear interpolation of a grey row at x (clamped).
inline double sample(const std::uint8_t* row, int cols, double x) {
  x = std::clamp(x, 0.0, cols - 1.0001);
  const int x0 = static_cast<int>(x);
  const double t = x - x0;
  return row[x0] * (1.0 - t) + row[x0 + 1] * t;
}

// ZNCC of the left window (rows y0..y1, cols x0..x1) against the right one shifted by -d.
double zncc(const cv::Mat& L, const cv::Mat& R, int y0, int y1, int x0, int x1, int d) {
  double sl = 0, sr = 0, sll = 0, srr = 0, slr = 0;
  int n = 0;
  for (int y = y0; y <= y1; ++y) {
    const std::uint8_t* lr = L.ptr<std::uint8_t>(y);
    const std::uint8_t* rr = R.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      const double a = lr[x], b = rr[x - d];
      sl += a;
      sr += b;
      sll += a * a;
      srr += b * b;
      slr += a * b;
      ++n;
    }
  }
  const double cov = slr - sl * sr / n;
  const double vl = sll - sl * sl / n, vr = srr - sr * sr / n;
  if (vl <= 1e-9 || vr <= 1e-9) return 0.0;
  return cov / std::sqrt(vl * vr);
}

// Gauss-Newton on the disparity of one window, bias-compensated.
double refine(const cv::Mat& L, const cv::Mat& R, int y0, int y1, int x0, int x1, double d) {
  const int cols = R.cols;
  const double d_start = d;
  for (int it = 0; it < 5; ++it) {
    double ml = 0, mr = 0;
    int n = 0;
    for (int y = y0; y <= y1; ++y) {
      const std::uint8_t* lr = L.ptr<std::uint8_t>(y);
      const std::uint8_t* rr = R.ptr<std::uint8_t>(y);
      for (int x = x0; x <= x1; ++x, ++n) {
        ml += lr[x];
        mr += sample(rr, cols, x - d);
      }
    }
    ml /= n;
    mr /= n;
    double num = 0, den = 0;
    for (int y = y0; y <= y1; ++y) {
      const std::uint8_t* lr = L.ptr<std::uint8_t>(y);
      const std::uint8_t* rr = R.ptr<std::uint8_t>(y);
      for (int x = x0; x <= x1; ++x) {
        const double xr = x - d;
        const double g = 0.5 * (sample(rr, cols, xr + 1.0) - sample(rr, cols, xr - 1.0));
        const double r = (lr[x] - ml) - (sample(rr, cols, xr) - mr);
        num += r * g;
        den += g * g;
      }
    }
    if (den < 1e-9) break;
    const double step = std::clamp(-num / den, -0.5, 0.5);
    d += step;
    if (std::abs(d - d_start) > 1.5) return d_start;
    if (std::abs(step) < 1e-3) break;
  }
  return d;
}

struct EdgePoint {
  double u, v, d;
  double w = 1.0;  // prior weight
};

struct PlaneFit {
  DisparityPlane plane;
  int inliers = 0;
  double rms = 0.0;
};

// Robust (Huber IRLS) fit of d = a u + b v + c; a = 0 when !fit_a.
PlaneFit fit_plane(const std::vector<EdgePoint>& pts, bool fit_a, double d_init) {
  PlaneFit f;
  std::vector<double> w(pts.size(), 1.0);
  Eigen::Vector3d p(0.0, 0.0, d_init);
  const double huber = 0.25;
  for (int it = 0; it < 8; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d j(fit_a ? pts[i].u : 0.0, pts[i].v, 1.0);
      const double wi = w[i] * pts[i].w;
      A += wi * j * j.transpose();
      rhs += wi * j * pts[i].d;
    }
    if (!fit_a) A(0, 0) = 1.0;
    p = A.ldlt().solve(rhs);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double r = std::abs(p(0) * pts[i].u + p(1) * pts[i].v + p(2) - pts[i].d);
      w[i] = r <= huber ? 1.0 : (r > 6 * huber ? 0.0 : huber / r);
    }
  }
  double ss = 0;
  for (const EdgePoint& e : pts) {
    const double r = p(0) * e.u + p(1) * e.v + p(2) - e.d;
    if (std::abs(r) <= 3 * huber) {
      ss += r * r;
      ++f.inliers;
    }
  }
  f.plane = {p(0), p(1), p(2)};
  f.rms = f.inliers ? std::sqrt(ss / f.inliers) : 0.0;
  return f;
}

struct CoarseMatch {
  bool ok = false;
  double disparity = 0.0, score = -2.0;
};

// The patch `t` of the left image along the epipolar band of the right one (half size when
// big), sub-pixel by a parabola. Near the left border a face's twin may lie partly outside
// the right image: the patch's leftmost columns (up to half of it) are left out so that
// disparities up to max_disparity can still be searched.
CoarseMatch match_patch(const cv::Mat& left_grey, const cv::Mat& right_grey, cv::Rect t,
                        const RegionStereoOptions& o) {
  CoarseMatch m;
  const int dmax = static_cast<int>(std::ceil(o.max_disparity));
  const int dmin = static_cast<int>(std::floor(o.min_disparity));
  const int crop = std::clamp(dmax - t.x, 0, t.width / 2);
  t.x += crop;
  t.width -= crop;
  const int bx0 = std::max(0, t.x - dmax);
  const int bx1 = std::min(right_grey.cols, t.x + t.width - dmin);
  if (t.width < 4 || bx1 - bx0 <= t.width) return m;
  const cv::Rect band(bx0, t.y, bx1 - bx0, t.height);
  const bool half = t.width >= 40 && t.height >= 40;  // small patches keep every pixel
  cv::Mat tpl = left_grey(t), strip = right_grey(band);
  if (half) {
    cv::resize(tpl, tpl, cv::Size(t.width / 2, t.height / 2), 0, 0, cv::INTER_AREA);
    cv::resize(strip, strip, cv::Size(band.width / 2, t.height / 2), 0, 0, cv::INTER_AREA);
  }
  if (strip.cols <= tpl.cols) return m;
  cv::Mat result;
  cv::matchTemplate(strip, tpl, result, cv::TM_CCOEFF_NORMED);
  double best = -2;
  cv::Point at;
  cv::minMaxLoc(result, nullptr, &best, nullptr, &at);
  double pos = at.x;
  if (at.x > 0 && at.x + 1 < result.cols)
    pos += parabola(result.at<float>(0, at.x - 1), result.at<float>(0, at.x),
                    result.at<float>(0, at.x + 1));
  const double scale = half ? 2.0 : 1.0;
  m.ok = true;
  m.disparity = t.x - (bx0 + pos * scale);
  m.score = best;
  return m;
}

}  // namespace

RegionStereo match_region(const cv::Mat& left_grey, const cv::Mat& left_dx,
                          const cv::Mat& right_grey, const cv::Rect& box_in, const cv::Mat& mask,
                          const RegionStereoOptions& o) {
  RegionStereo out;
  const cv::Rect image(0, 0, left_grey.cols, left_grey.rows);
  const cv::Rect box = box_in & image;
  if (box.width < 4 || box.height < 8 || mask.size() != box_in.size()) return out;

  // 1. Coarse disparity: the region's patch along the epipolar line. A slanted face spreads
  // its disparities over the patch, so when the whole patch matches poorly its two halves
  // are matched on their own and must both match.
  {
    const int margin = 4;
    const cv::Rect t =
        cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        image;
    CoarseMatch m = match_patch(left_grey, right_grey, t, o);
    if (m.score < o.min_match_score && t.width >= 16) {
      const int hw = t.width / 2;
      const CoarseMatch a = match_patch(left_grey, right_grey, cv::Rect(t.x, t.y, hw, t.height), o);
      const CoarseMatch b =
          match_patch(left_grey, right_grey, cv::Rect(t.x + hw, t.y, t.width - hw, t.height), o);
      if (a.ok && b.ok && std::min(a.score, b.score) >= o.min_match_score)
        m = {true, 0.5 * (a.disparity + b.disparity), std::min(a.score, b.score)};
    }
    if (!m.ok) return out;
    out.coarse_disparity = m.disparity;
    out.match_score = m.score;
  }
  const double d0 = out.coarse_disparity;
  {
    const double x0 = box.x - d0, x1 = box.x + box.width - d0;
    const double inside = std::min<double>(x1, image.width) - std::max(0.0, x0);
    out.right_inside = std::clamp(inside / box.width, 0.0, 1.0);
  }
  if (out.match_score < o.min_match_score || d0 < o.min_disparity || d0 > o.max_disparity)
    return out;

  // 2. Boundary edges row by row. Each side first gets its own coarse disparity from a
  // strip along it (a slanted face has different disparities at its two sides).
  std::vector<EdgePoint> pts;
  int per_side[2] = {0, 0};
  const int y_begin = box.y + std::max(o.half_rows, static_cast<int>(0.05 * box.height));
  const int y_end =
      box.y + box.height - std::max(o.half_rows + 1, static_cast<int>(0.05 * box.height));
  std::vector<int> row_first, row_last, row_y;
  for (int y = y_begin; y < y_end; y += o.row_step) {
    if (y - o.half_rows < 0 || y + o.half_rows >= image.height) continue;
    const std::uint8_t* mrow = mask.ptr<std::uint8_t>(y - box_in.y);
    int first = -1, last = -1;
    for (int x = 0; x < mask.cols; ++x)
      if (mrow[x]) {
        if (first < 0) first = x;
        last = x;
      }
    if (first < 0) continue;
    row_y.push_back(y);
    row_first.push_back(box_in.x + first);
    row_last.push_back(box_in.x + last);
  }
  if (row_y.size() < 3) return out;
  int side_d[2];
  double side_fine[2] = {0, 0}, side_u[2] = {0, 0}, side_score[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    std::vector<int> xs = side == 0 ? row_first : row_last;
    std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 2), xs.end());
    const int xm = xs[xs.size() / 2];
    const int half = 10, range = 15;
    const cv::Rect strip =
        cv::Rect(xm - half, row_y.front(), 2 * half + 1, row_y.back() - row_y.front() + 1) & image;
    side_d[side] = static_cast<int>(std::lround(d0));
    const int lo = std::max(static_cast<int>(o.min_disparity), side_d[side] - range);
    const int hi = std::min(static_cast<int>(o.max_disparity), side_d[side] + range);
    const int bx0 = strip.x - hi, bx1 = strip.x + strip.width - lo;
    // A narrow, short region (an extinguisher) has one disparity: its strips would only see
    // the background around it. A narrow but tall one is a face seen edge-on (an oblique
    // door), whose sides lie at very different depths, each shared with its wall.
    if (box.width < 4 * half && box.height < 5 * box.width) continue;
    if (strip.width < 2 * half || bx0 < 0 || bx1 > image.width || hi <= lo) continue;
    cv::Mat result;
    cv::matchTemplate(right_grey(cv::Rect(bx0, strip.y, bx1 - bx0, strip.height)), left_grey(strip),
                      result, cv::TM_CCOEFF_NORMED);
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(result, nullptr, &best, nullptr, &at);
    if (best >= o.min_match_score) {
      side_d[side] = strip.x - (bx0 + at.x);
      double pos = at.x;
      if (at.x > 0 && at.x + 1 < result.cols)
        pos += parabola(result.at<float>(0, at.x - 1), result.at<float>(0, at.x),
                        result.at<float>(0, at.x + 1));
      side_fine[side] = strip.x - (bx0 + pos);
      side_u[side] = xm;
      side_score[side] = best;
    }
  }
  out.side_disparity[0] = side_d[0];
  out.side_disparity[1] = side_d[1];
  for (std::size_t ri = 0; ri < row_y.size(); ++ri) {
    const int y = row_y[ri];
    const int first = row_first[ri] - box_in.x, last = row_last[ri] - box_in.x;
    const short* dxr = left_dx.ptr<short>(y);
    for (int side = 0; side < 2; ++side) {
      const int xb = box_in.x + (side == 0 ? first : last);
      int xe = -1, best = 0;
      // The outline may hold a pixel or two of the neighbour, and a frame around the face
      // may carry the stronger edge (at the same depth): the strongest edge from a few
      // pixels inside to a tenth of the width outside.
      const int out_px = std::max(2, box.width / 10);
      const int lo = side == 0 ? xb - out_px : xb - 5, hi = side == 0 ? xb + 5 : xb + out_px;
      for (int x = std::max(1, lo); x <= std::min(image.width - 2, hi); ++x)
        if (std::abs(dxr[x]) > best) {
          best = std::abs(dxr[x]);
          xe = x;
        }
      if (xe < 0 || best < o.min_edge_gradient) continue;
      const int x0 = side == 0 ? xe - o.outside_cols : xe - o.inside_cols;
      const int x1 = side == 0 ? xe + o.inside_cols : xe + o.outside_cols;
      if (x0 < 0 || x1 >= image.width) continue;
      double best_score = -2;
      int best_d = -1;
      const int di0 = side_d[side];
      for (int d = di0 - o.search; d <= di0 + o.search; ++d) {
        if (d < 1 || x0 - d - 2 < 0) continue;
        const double s = zncc(left_grey, right_grey, y - o.half_rows, y + o.half_rows, x0, x1, d);
        if (s > best_score) {
          best_score = s;
          best_d = d;
        }
      }
      if (best_d < 0 || best_score < o.min_edge_score) continue;
      const double d = refine(left_grey, right_grey, y - o.half_rows, y + o.half_rows, x0, x1,
                              static_cast<double>(best_d));
      // Sub-pixel position of the edge itself (the gradient peak) for the plane's u.
      double u = xe;
      if (xe > 0 && xe + 1 < image.width)
        u += parabola(std::abs(dxr[xe - 1]), std::abs(dxr[xe]), std::abs(dxr[xe + 1]));
      pts.push_back({u, static_cast<double>(y), d, 1.0});
      out.samples.emplace_back(static_cast<float>(u), static_cast<float>(y), static_cast<float>(d));
      ++per_side[side];
    }
  }
  const int min_side = 4;
  out.sides = (per_side[0] >= min_side) + (per_side[1] >= min_side);
  if (pts.size() < 6 || out.sides == 0) return out;
  // A side without edge points (a weak outline) still lends its strip's disparity, so that
  // the slope of an oblique face is kept.
  if (out.sides == 1) {
    const int missing = per_side[0] >= min_side ? 1 : 0;
    if (side_score[missing] >= o.min_strip_score) {
      const int n = std::max(4, static_cast<int>(pts.size()) / 4);
      for (int k = 0; k < n; ++k) {
        const double v = row_y.front() + (row_y.back() - row_y.front()) * (k + 0.5) / n;
        pts.push_back({side_u[missing], v, side_fine[missing], 1.0});
      }
      out.sides = 2;
    }
  }

  // 3. Robust plane fit (Huber IRLS); with one side only, a vertical line of points cannot
  // tell the slope along u, so the plane is taken fronto-parallel along u.
  const bool fit_a = out.sides == 2;
  const PlaneFit edge_fit = fit_plane(pts, fit_a, d0);
  out.plane = edge_fit.plane;
  out.edge_points = edge_fit.inliers;
  out.rms = edge_fit.rms;
  const double dc = out.plane.at(box.x + 0.5 * box.width, box.y + 0.5 * box.height);
  out.ok = edge_fit.inliers >= 6 && dc >= o.min_disparity && dc <= o.max_disparity;
  if (!out.ok || !o.surroundings) return out;

  // 4. The surroundings: textured patches in bands beside and above the region, matched
  // with sub-pixel refinement. A face set flush in a wall (a door) shares the wall's plane,
  // and smooth texture is free of the half-pixel quantization that vertical outline edges
  // carry in both images. Edge points stay in the fit with a small weight.
  std::vector<EdgePoint> all = pts;
  for (auto& e : all) e.w = o.edge_weight;
  const int hw = o.patch_half, step = o.patch_step;
  const int gap = std::max(4, static_cast<int>(o.surround_gap * box.width));
  const int band =
      std::max({3 * step, static_cast<int>(o.surround_band * box.width), o.min_surround_band});
  const cv::Rect bands[3] = {
      cv::Rect(box.x - gap - band, box.y, band, box.height),
      cv::Rect(box.x + box.width + gap, box.y, band, box.height),
      cv::Rect(box.x - gap - band / 2, box.y - gap - band, box.width + 2 * gap + band, band)};
  const cv::Rect safe(hw + 2, hw, image.width - 2 * hw - 4, image.height - 2 * hw);
  int context = 0;
  for (const cv::Rect& bnd : bands) {
    const cv::Rect r = bnd & safe;
    for (int y = r.y + step / 2; y < r.y + r.height; y += step) {
      for (int x = r.x + step / 2; x < r.x + r.width; x += step) {
        const int y0 = y - hw, y1 = y + hw, x0 = x - hw, x1 = x + hw;
        // Texture enough to match (grey-level spread of the window).
        double sum = 0, sum2 = 0;
        for (int yy = y0; yy <= y1; ++yy) {
          const std::uint8_t* row = left_grey.ptr<std::uint8_t>(yy);
          for (int xx = x0; xx <= x1; ++xx) {
            sum += row[xx];
            sum2 += static_cast<double>(row[xx]) * row[xx];
          }
        }
        const double n = (2.0 * hw + 1) * (2.0 * hw + 1);
        const double sd = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
        if (sd < o.min_patch_std) continue;
        const double dp = out.plane.at(x, y);
        const int di = static_cast<int>(std::lround(dp));
        double best_score = -2;
        int best_d = -1;
        for (int d = di - 2; d <= di + 2; ++d) {
          if (d < 1 || x0 - d - 2 < 0) continue;
          const double sc = zncc(left_grey, right_grey, y0, y1, x0, x1, d);
          if (sc > best_score) {
            best_score = sc;
            best_d = d;
          }
        }
        if (best_d < 0 || best_score < o.min_patch_score) continue;
        const double d = refine(left_grey, right_grey, y0, y1, x0, x1, best_d);
        all.push_back({static_cast<double>(x), static_cast<double>(y), d, 1.0});
        ++context;
      }
    }
  }
  out.surround_points = context;
  if (context < o.min_surround_points) return out;
  const PlaneFit joint = fit_plane(all, true, dc);
  // Only when the surroundings agree with the outline (the face is flush with them).
  const double cu = box.x + 0.5 * box.width, cv_ = box.y + 0.5 * box.height;
  const double left_u = box.x, right_u = box.x + box.width;
  double dev = 0.0;
  if (fit_a) {
    dev = std::max({std::abs(joint.plane.at(cu, cv_) - out.plane.at(cu, cv_)),
                    std::abs(joint.plane.at(left_u, cv_) - out.plane.at(left_u, cv_)),
                    std::abs(joint.plane.at(right_u, cv_) - out.plane.at(right_u, cv_))});
  } else {
    // One side seen (the other beyond the right image's border): the outline's plane has no
    // slope along u, so only the seen side can be compared; the surroundings give the slope.
    const double seen_u = per_side[0] >= min_side ? left_u : right_u;
    dev = std::max(std::abs(joint.plane.at(seen_u, box.y + 0.25 * box.height) -
                            out.plane.at(seen_u, box.y + 0.25 * box.height)),
                   std::abs(joint.plane.at(seen_u, box.y + 0.75 * box.height) -
                            out.plane.at(seen_u, box.y + 0.75 * box.height)));
  }
  if (dev <= o.max_surround_deviation && joint.inliers >= o.min_surround_points) {
    out.surround_plane = joint.plane;
    out.surround_ok = true;
  }
  return out;
}

}  // namespace comap::master::landmarks
