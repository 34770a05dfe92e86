#include "landmarks/sojka_corners.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace comap::master::landmarks {

namespace {

constexpr double kPi = 3.14159265358979323846;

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

struct Accum {
  double w = 0, s1 = 0, s2 = 0;
  // For the sub-pixel position: sum w n n^T and sum w n n^T X.
  double mxx = 0, mxy = 0, myy = 0, bx = 0, by = 0;
};

// Sojka's sums at the (sub-pixel) point q over the integer neighbourhood around it.
Accum accumulate(const cv::Mat& gx, const cv::Mat& gy, double qx, double qy, double ref_angle,
                 const SojkaOptions& o, bool with_position) {
  Accum acc;
  const int r = o.mask_radius;
  const int cx = static_cast<int>(std::lround(qx)), cy = static_cast<int>(std::lround(qy));
  const double inv_w = 1.0 / (2.0 * o.sigma_w * o.sigma_w);
  const double inv_d = 1.0 / (2.0 * o.sigma_d * o.sigma_d);
  const double d_cut = 3.0 * o.sigma_d;
  const double g2_min = o.min_grad * o.min_grad;
  for (int y = cy - r; y <= cy + r; ++y) {
    if (y < 0 || y >= gx.rows) continue;
    const float* gxr = gx.ptr<float>(y);
    const float* gyr = gy.ptr<float>(y);
    for (int x = cx - r; x <= cx + r; ++x) {
      if (x < 0 || x >= gx.cols) continue;
      const double ax = gxr[x], ay = gyr[x];
      const double g2 = ax * ax + ay * ay;
      if (g2 < g2_min) continue;
      const double g = std::sqrt(g2);
      const double nx = ax / g, ny = ay / g;
      const double rx = x - qx, ry = y - qy;
      const double d = std::abs(rx * nx + ry * ny);
      if (d > d_cut) continue;
      const double w = g * std::exp(-(rx * rx + ry * ry) * inv_w - d * d * inv_d);
      const double delta = wrap(std::atan2(ay, ax) - ref_angle);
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

double reference_angle(const cv::Mat& gx, const cv::Mat& gy, int x, int y) {
  return std::atan2(gy.at<float>(y, x), gx.at<float>(y, x));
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
  const int ox = roi.x - padded.x, oy = roi.y - padded.y;  // roi origin inside padded
  const double cand_g2 = 0.25 * o.min_grad * o.min_grad;

  std::vector<Corner> found;
  for (int y = 0; y < roi.height; ++y) {
    const int py = y + oy;
    if (py < 0 || py >= gx.rows) continue;
    const std::uint8_t* mrow = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    const float* gxr = gx.ptr<float>(py);
    const float* gyr = gy.ptr<float>(py);
    for (int x = 0; x < roi.width; ++x) {
      if (mrow && !mrow[x]) continue;
      const int px = x + ox;
      if (px < 0 || px >= gx.cols) continue;
      const double g2 = gxr[px] * gxr[px] + gyr[px] * gyr[px];
      if (g2 < cand_g2) continue;
      const double ref = std::atan2(gyr[px], gxr[px]);
      const SojkaMeasure m = measure_from(accumulate(gx, gy, px, py, ref, o, false));
      if (m.apparentness < o.min_apparentness || m.angle < o.min_angle) continue;
      Corner c;
      c.position = cv::Point2f(static_cast<float>(px), static_cast<float>(py));
      c.response = static_cast<float>(m.response);
      c.angle = static_cast<float>(m.angle);
      found.push_back(c);
    }
  }
  // Local maxima of the response only.
  std::vector<Corner> maxima;
  {
    cv::Mat resp(gx.size(), CV_32F, cv::Scalar(0));
    for (const Corner& c : found)
      resp.at<float>(static_cast<int>(c.position.y), static_cast<int>(c.position.x)) = c.response;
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
  }
  std::vector<Corner> best = suppress(std::move(maxima), options.min_distance, options.max_corners);
  for (Corner& c : best) {
    double qx = c.position.x, qy = c.position.y;
    if (o.subpixel) {
      const double ref = reference_angle(gx, gy, static_cast<int>(qx), static_cast<int>(qy));
      for (int it = 0; it < 3; ++it) {
        const Accum a = accumulate(gx, gy, qx, qy, ref, o, true);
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
  return measure_from(accumulate(gx, gy, q.x, q.y, reference_angle(gx, gy, x, y), options, false));
}

}  // namespace comap::master::landmarks
