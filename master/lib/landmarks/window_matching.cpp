#include "landmarks/window_matching.h"

#include <cstdint>

namespace comap::master::landmarks {

namespace {

// Linear interpolation of a grey row at x (clamped).
inline double sample(const std::uint8_t* row, int cols, double x) {
  x = std::clamp(x, 0.0, cols - 1.0001);
  const int x0 = static_cast<int>(x);
  const double t = x - x0;
  return row[x0] * (1.0 - t) + row[x0 + 1] * t;
}

}  // namespace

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

DisparityMatch best_disparity(const cv::Mat& L, const cv::Mat& R, int y0, int y1, int x0, int x1,
                              int d_lo, int d_hi) {
  DisparityMatch best;
  for (int d = d_lo; d <= d_hi; ++d) {
    if (d < 1 || x0 - d - 2 < 0) continue;
    const double s = zncc(L, R, y0, y1, x0, x1, d);
    if (s > best.score) {
      best.score = s;
      best.disparity = d;
    }
  }
  return best;
}

double refine_disparity(const cv::Mat& L, const cv::Mat& R, int y0, int y1, int x0, int x1,
                        double d) {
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

}  // namespace comap::master::landmarks
