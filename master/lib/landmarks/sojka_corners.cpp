#include "landmarks/sojka_corners.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "geometry/angles.h"

namespace comap::master::landmarks {

namespace {

using geometry::kPi;

double wrap(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// Smoothed gradient of a padded crop (grey levels per pixel).
void gradient(const cv::Mat& grey_crop, double sigma, cv::Mat& gx, cv::Mat& gy) {
  cv::Mat f;
  grey_crop.convertTo(f, CV_32F);
  if (sigma > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
}

// The smoothed gradient of a crop as size, unit direction and angle per pixel.
struct GradField {
  int cols = 0, rows = 0;
  std::vector<float> g, nx, ny, phi;
  GradField(const cv::Mat& gx, const cv::Mat& gy) : cols(gx.cols), rows(gx.rows) {
    const std::size_t n = static_cast<std::size_t>(cols) * rows;
    g.resize(n);
    nx.resize(n);
    ny.resize(n);
    phi.resize(n);
    for (int y = 0; y < rows; ++y) {
      const float* ax = gx.ptr<float>(y);
      const float* ay = gy.ptr<float>(y);
      for (int x = 0; x < cols; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * cols + x;
        const float m = std::sqrt(ax[x] * ax[x] + ay[x] * ay[x]);
        g[i] = m;
        nx[i] = m > 0 ? ax[x] / m : 0.0f;
        ny[i] = m > 0 ? ay[x] / m : 0.0f;
        phi[i] = std::atan2(ay[x], ax[x]);
      }
    }
  }
};

struct Accum {
  double w = 0, s1 = 0, s2 = 0;
  // For the sub-pixel position: sum w n n^T and sum w n n^T X.
  double mxx = 0, mxy = 0, myy = 0, bx = 0, by = 0;
};

// Sojka's sums at the (sub-pixel) point q over the integer neighbourhood around it;
// gradients count from min_grad on.
Accum accumulate(const GradField& f, double qx, double qy, double ref_angle, double min_grad,
                 const SojkaOptions& o, bool with_position) {
  Accum acc;
  const int r = o.mask_radius;
  const int cx = static_cast<int>(std::lround(qx)), cy = static_cast<int>(std::lround(qy));
  const double inv_w = 1.0 / (2.0 * o.sigma_w * o.sigma_w);
  const double inv_d = 1.0 / (2.0 * o.sigma_d * o.sigma_d);
  const double d_cut = 3.0 * o.sigma_d;
  for (int y = std::max(0, cy - r); y <= std::min(f.rows - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(f.cols - 1, cx + r); ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * f.cols + x;
      const double g = f.g[i];
      if (g < min_grad) continue;
      const double nx = f.nx[i], ny = f.ny[i];
      const double rx = x - qx, ry = y - qy;
      const double d = std::abs(rx * nx + ry * ny);
      if (d > d_cut) continue;
      const double w = g * std::exp(-(rx * rx + ry * ry) * inv_w - d * d * inv_d);
      const double delta = wrap(f.phi[i] - ref_angle);
      acc.w += w;
      acc.s1 += w * delta;
      acc.s2 += w * delta * delta;
      if (with_position) {
        const double nxx = w * nx * nx, nxy = w * nx * ny, nyy = w * ny * ny;
        acc.mxx += nxx;
        acc.mxy += nxy;
        acc.myy += nyy;
        acc.bx += nxx * x + nxy * y;
        acc.by += nxy * x + nyy * y;
      }
    }
  }
  return acc;
}

SojkaMeasure measure_from(const Accum& acc) {
  SojkaMeasure m;
  if (acc.w <= 0) return m;
  const double mean = acc.s1 / acc.w;
  const double var = std::max(0.0, acc.s2 / acc.w - mean * mean);
  m.apparentness = acc.w;
  m.angle = 2.0 * std::sqrt(var);
  m.response = acc.w * var;
  return m;
}

std::vector<Corner> suppress(std::vector<Corner> c, double min_distance, int max_corners) {
  std::sort(c.begin(), c.end(),
            [](const Corner& a, const Corner& b) { return a.response > b.response; });
  std::vector<Corner> out;
  const double d2 = min_distance * min_distance;
  for (const Corner& k : c) {
    bool keep = true;
    for (const Corner& o : out) {
      const double dx = k.position.x - o.position.x, dy = k.position.y - o.position.y;
      if (dx * dx + dy * dy < d2) {
        keep = false;
        break;
      }
    }
    if (keep) out.push_back(k);
    if (static_cast<int>(out.size()) >= max_corners) break;
  }
  return out;
}

std::vector<Corner> sojka(const cv::Mat& grey, const cv::Rect& roi, const cv::Mat& mask,
                          const CornerOptions& options) {
  const SojkaOptions& o = options.sojka;
  const int pad = o.mask_radius + 2 + static_cast<int>(std::ceil(3 * o.smoothing_sigma));
  const cv::Rect padded =
      cv::Rect(roi.x - pad, roi.y - pad, roi.width + 2 * pad, roi.height + 2 * pad) &
      cv::Rect(0, 0, grey.cols, grey.rows);
  cv::Mat gx, gy;
  gradient(grey(padded), o.smoothing_sigma, gx, gy);
  const GradField field(gx, gy);
  const int ox = roi.x - padded.x, oy = roi.y - padded.y;  // roi origin inside padded

  // The region's contrast: 90th percentile of the gradient size over its edge pixels.
  std::vector<float> edge_g;
  for (int y = 0; y < roi.height; ++y) {
    const std::uint8_t* mrow = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      if (mrow && !mrow[x]) continue;
      const float g = field.g[static_cast<std::size_t>(y + oy) * field.cols + x + ox];
      if (g > o.min_grad) edge_g.push_back(g);
    }
  }
  if (edge_g.empty()) return {};
  auto at90 = edge_g.begin() + static_cast<std::ptrdiff_t>(0.9 * (edge_g.size() - 1));
  std::nth_element(edge_g.begin(), at90, edge_g.end());
  const double g_ref = *at90;
  const double min_grad = std::max(o.min_grad, o.relative_grad * g_ref);
  const double min_app = std::max(o.min_apparentness, o.relative_apparentness * g_ref);

  std::vector<Corner> found;
  cv::Mat resp(gx.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < roi.height; ++y) {
    const int py = y + oy;
    const std::uint8_t* mrow = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      if (mrow && !mrow[x]) continue;
      const int px = x + ox;
      const std::size_t i = static_cast<std::size_t>(py) * field.cols + px;
      if (field.g[i] < 0.5 * min_grad) continue;
      const SojkaMeasure m =
          measure_from(accumulate(field, px, py, field.phi[i], min_grad, o, false));
      if (m.apparentness < min_app || m.angle < o.min_angle) continue;
      Corner c;
      c.position = cv::Point2f(static_cast<float>(px), static_cast<float>(py));
      c.response = static_cast<float>(m.response);
      c.angle = static_cast<float>(m.angle);
      resp.at<float>(py, px) = c.response;
      found.push_back(c);
    }
  }
  // Local maxima of the response only.
  std::vector<Corner> maxima;
  const int rr = std::max(1, static_cast<int>(options.min_distance / 2));
  for (const Corner& c : found) {
    const int cx = static_cast<int>(c.position.x), cy = static_cast<int>(c.position.y);
    bool is_max = true;
    for (int y = std::max(0, cy - rr); y <= std::min(resp.rows - 1, cy + rr) && is_max; ++y)
      for (int x = std::max(0, cx - rr); x <= std::min(resp.cols - 1, cx + rr); ++x)
        if (resp.at<float>(y, x) > c.response) {
          is_max = false;
          break;
        }
    if (is_max) maxima.push_back(c);
  }
  std::vector<Corner> best = suppress(std::move(maxima), options.min_distance, options.max_corners);
  for (Corner& c : best) {
    double qx = c.position.x, qy = c.position.y;
    if (o.subpixel) {
      const double ref =
          field.phi[static_cast<std::size_t>(qy) * field.cols + static_cast<int>(qx)];
      for (int it = 0; it < 3; ++it) {
        const Accum a = accumulate(field, qx, qy, ref, min_grad, o, true);
        const double det = a.mxx * a.myy - a.mxy * a.mxy;
        const double tr = a.mxx + a.myy;
        if (!(tr > 0) || det < 1e-3 * tr * tr) break;  // one direction only: no point
        const double nx = (a.myy * a.bx - a.mxy * a.by) / det;
        const double ny = (-a.mxy * a.bx + a.mxx * a.by) / det;
        if (std::hypot(nx - c.position.x, ny - c.position.y) > 2.0) break;
        const bool done = std::hypot(nx - qx, ny - qy) < 0.01;
        qx = nx;
        qy = ny;
        if (done) break;
      }
    }
    c.position = cv::Point2f(static_cast<float>(qx + padded.x), static_cast<float>(qy + padded.y));
  }
  return best;
}

std::vector<Corner> opencv_corners(bool harris, const cv::Mat& grey, const cv::Rect& roi,
                                   const cv::Mat& mask, const CornerOptions& o) {
  std::vector<cv::Point2f> pts;
  const cv::Mat full_mask = mask.empty() ? cv::Mat(roi.size(), CV_8U, cv::Scalar(255)) : mask;
  cv::goodFeaturesToTrack(grey(roi), pts, o.max_corners, o.quality_level, o.min_distance, full_mask,
                          o.block_size, harris, o.harris_k);
  if (o.opencv_subpixel && !pts.empty()) {
    // Refine on the whole image so that the window may reach outside the roi.
    for (auto& p : pts) p += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    cv::cornerSubPix(grey, pts, cv::Size(3, 3), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01));
  } else {
    for (auto& p : pts) p += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
  }
  std::vector<Corner> out;
  out.reserve(pts.size());
  float rank = static_cast<float>(pts.size());
  for (const auto& p : pts) out.push_back({p, rank--, 0.0f});  // strongest first
  return out;
}

}  // namespace

const char* to_string(CornerMethod method) {
  switch (method) {
    case CornerMethod::sojka:
      return "sojka";
    case CornerMethod::shi_tomasi:
      return "shi_tomasi";
    case CornerMethod::harris:
      return "harris";
  }
  return "?";
}

std::vector<Corner> detect_corners(CornerMethod method, const cv::Mat& grey, const cv::Rect& roi_in,
                                   const cv::Mat& mask, const CornerOptions& options) {
  const cv::Rect roi = roi_in & cv::Rect(0, 0, grey.cols, grey.rows);
  if (roi.area() == 0) return {};
  cv::Mat m = mask;
  if (!m.empty() && m.size() != roi_in.size()) m = cv::Mat();
  if (!m.empty() && roi != roi_in)
    m = m(cv::Rect(roi.x - roi_in.x, roi.y - roi_in.y, roi.width, roi.height)).clone();
  switch (method) {
    case CornerMethod::sojka:
      return sojka(grey, roi, m, options);
    case CornerMethod::shi_tomasi:
      return opencv_corners(false, grey, roi, m, options);
    case CornerMethod::harris:
      return opencv_corners(true, grey, roi, m, options);
  }
  return {};
}

SojkaMeasure sojka_measure(const cv::Mat& gx, const cv::Mat& gy, cv::Point2f q,
                           const SojkaOptions& options) {
  const int x = static_cast<int>(std::lround(q.x)), y = static_cast<int>(std::lround(q.y));
  if (x < 0 || y < 0 || x >= gx.cols || y >= gx.rows) return {};
  const GradField field(gx, gy);
  const double ref = field.phi[static_cast<std::size_t>(y) * field.cols + x];
  const SojkaMeasure m =
      measure_from(accumulate(field, q.x, q.y, ref, options.min_grad, options, false));
  return m;
}

}  // namespace comap::master::landmarks
