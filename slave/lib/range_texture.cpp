#include "range_texture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

namespace comap::slave {

using camera::PinholeCamera;

namespace {

// floor and ceil to int without a libm call (|x| well inside the int range).
inline int floor_int(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}
inline int ceil_int(float x) {
  const int i = static_cast<int>(x);
  return i + (x > static_cast<float>(i));
}

}  // namespace

RangeTexturer::RangeTexturer(const PinholeCamera& camera, const Eigen::Isometry3d& T_camera_sensor,
                             const TextureOptions& options)
    : camera_(camera),
      T_camera_sensor_(T_camera_sensor),
      options_(options),
      continuity_{static_cast<float>(options.edge_factor), static_cast<float>(options.edge_noise)} {
  if (camera_.width <= 0 || camera_.height <= 0 || !(camera_.fx > 0.0) || !(camera_.fy > 0.0))
    throw std::invalid_argument("RangeTexturer: camera size and focal lengths must be positive");
  options_.depth_cell = std::max(1, options_.depth_cell);
  grid_w_ = (camera_.width + options_.depth_cell - 1) / options_.depth_cell;
  grid_h_ = (camera_.height + options_.depth_cell - 1) / options_.depth_cell;
}

// Draws one triangle (vertices in z-buffer cell units, with inverse depth) into the
// z-buffer: every cell whose centre lies inside takes the nearer of its depth and the
// triangle's, interpolated linearly in 1 / z (exact for a plane under perspective). Works
// row by row: the barycentric weights are linear in x, so each row's span of covered cells
// is solved for, then filled with stepped depth.
void RangeTexturer::rasterize(float u0, float v0, float iz0, float u1, float v1, float iz1,
                              float u2, float v2, float iz2) {
  const float area = (u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0);
  if (std::abs(area) < 1e-6f) return;
  const int y_lo = std::max(0, ceil_int(std::min({v0, v1, v2}) - 0.5f));
  const int y_hi = std::min(grid_h_ - 1, floor_int(std::max({v0, v1, v2}) - 0.5f));
  const float x_min = std::min({u0, u1, u2}), x_max = std::max({u0, u1, u2});
  if (y_lo > y_hi || x_max < 0.5f || x_min > grid_w_ - 0.5f) return;
  // w_k(x, y) = a_k x + b_k(y), b_k linear in y; w0 = 1 - w1 - w2.
  const float inv_area = 1.0f / area;
  const float a[3] = {(v1 - v2) * inv_area, (v2 - v0) * inv_area, (v0 - v1) * inv_area};
  const float c[3] = {(u2 - u1) * inv_area, (u0 - u2) * inv_area, (u1 - u0) * inv_area};
  // b_k(py) = c_k * py + e_k, from w_k(u_k, v_k) = 1 at the own vertex.
  const float e[3] = {1.0f - a[0] * u0 - c[0] * v0, 1.0f - a[1] * u1 - c[1] * v1,
                      1.0f - a[2] * u2 - c[2] * v2};
  float inv_a[3];
  for (int k = 0; k < 3; ++k) inv_a[k] = std::abs(a[k]) < 1e-12f ? 0.0f : 1.0f / a[k];
  const float slope = a[0] * iz0 + a[1] * iz1 + a[2] * iz2;  // d(1/z)/dx
  const float iz_c = c[0] * iz0 + c[1] * iz1 + c[2] * iz2;   // d(1/z)/dy
  const float iz_e = e[0] * iz0 + e[1] * iz1 + e[2] * iz2;
  constexpr float kEps = 1e-4f;
  for (int y = y_lo; y <= y_hi; ++y) {
    const float py = y + 0.5f;
    float lo = x_min, hi = x_max;  // the span of px with every weight >= -kEps
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      const float b = c[k] * py + e[k];
      if (inv_a[k] == 0.0f) {
        empty = empty || b < -kEps;
      } else if (a[k] > 0.0f) {
        lo = std::max(lo, (-kEps - b) * inv_a[k]);
      } else {
        hi = std::min(hi, (-kEps - b) * inv_a[k]);
      }
    }
    if (empty) continue;
    const int x_lo = std::max(0, ceil_int(lo - 0.5f));
    const int x_hi = std::min(grid_w_ - 1, floor_int(hi - 0.5f));
    if (x_lo > x_hi) continue;
    float* row = inv_depth_.data() + static_cast<std::size_t>(y) * grid_w_;
    float iz = slope * (x_lo + 0.5f) + iz_c * py + iz_e;
    for (int x = x_lo; x <= x_hi; ++x, iz += slope) row[x] = std::max(row[x], iz);
  }
}

namespace {

// A return's colour: bilinear between the four pixel centres around (u, v), clamped at the
// border; `out` receives RGB from a BGR (or grey) image.
void sample_colour(const cv::Mat& camera_image, float u, float v, std::uint8_t* out) {
  const int width = camera_image.cols, height = camera_image.rows;
  const float uc = std::clamp(u, 0.0f, static_cast<float>(width - 1));
  const float vc = std::clamp(v, 0.0f, static_cast<float>(height - 1));
  const int x0 = std::min(static_cast<int>(uc), width - 1);
  const int y0 = std::min(static_cast<int>(vc), height - 1);
  const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  const float fu = uc - x0, fv = vc - y0;
  const float w00 = (1 - fu) * (1 - fv), w10 = fu * (1 - fv), w01 = (1 - fu) * fv, w11 = fu * fv;
  if (camera_image.type() == CV_8UC1) {
    const float g =
        w00 * camera_image.at<std::uint8_t>(y0, x0) + w10 * camera_image.at<std::uint8_t>(y0, x1) +
        w01 * camera_image.at<std::uint8_t>(y1, x0) + w11 * camera_image.at<std::uint8_t>(y1, x1);
    out[0] = out[1] = out[2] = static_cast<std::uint8_t>(std::clamp(g, 0.0f, 255.0f) + 0.5f);
    return;
  }
  const cv::Vec3b& p00 = camera_image.at<cv::Vec3b>(y0, x0);
  const cv::Vec3b& p10 = camera_image.at<cv::Vec3b>(y0, x1);
  const cv::Vec3b& p01 = camera_image.at<cv::Vec3b>(y1, x0);
  const cv::Vec3b& p11 = camera_image.at<cv::Vec3b>(y1, x1);
  for (int ch = 0; ch < 3; ++ch) {  // BGR in, RGB out
    const float x = w00 * p00[ch] + w10 * p10[ch] + w01 * p01[ch] + w11 * p11[ch];
    out[2 - ch] = static_cast<std::uint8_t>(std::clamp(x, 0.0f, 255.0f) + 0.5f);
  }
}

}  // namespace

TextureStats RangeTexturer::texture(range::RangeImage& image, const cv::Mat& input_image) {
  if (!image.is_consistent())
    throw std::invalid_argument("RangeTexturer: range image sizes are inconsistent");
  if (input_image.type() != CV_8UC3 && input_image.type() != CV_8UC1)
    throw std::invalid_argument("RangeTexturer: camera image must be CV_8UC3 (BGR) or CV_8UC1");
  if (input_image.cols != camera_.width || input_image.rows != camera_.height)
    throw std::invalid_argument("RangeTexturer: camera image size differs from the camera's");
  // A return's colour is the mean over its footprint, not one noisy pixel.
  const cv::Mat* camera_image = &input_image;
  if (options_.footprint > 1) {
    cv::blur(input_image, blurred_, cv::Size(options_.footprint, options_.footprint),
             cv::Point(-1, -1), cv::BORDER_REPLICATE);
    camera_image = &blurred_;
  }
  const range::BeamGrid grid(image);
  TextureStats stats;
  project_returns(image, grid, stats);
  fill_depth_buffer(image, grid);
  colour_returns(image, *camera_image, stats);
  return stats;
}

// Points in the camera frame (the edge tests need them too) and their projections; clears
// the colours and every per-image buffer.
void RangeTexturer::project_returns(range::RangeImage& image, const range::BeamGrid& grid,
                                    TextureStats& stats) {
  const int rows = image.rows, cols = image.cols;
  const std::size_t n = image.size();
  image.colours_rgb.assign(3 * n, 0);
  image.colour_seen.assign(n, 0);
  u_.assign(n, 0.0f);
  v_.assign(n, 0.0f);
  z_.assign(n, 0.0f);
  iz_.assign(n, 0.0f);
  gu_.assign(n, 0.0f);
  gv_.assign(n, 0.0f);
  slope_.assign(n, 0.0f);
  inv_depth_.assign(static_cast<std::size_t>(grid_w_) * grid_h_, 0.0f);
  pc_.assign(n, Eigen::Vector3f::Zero());
  valid_.assign(n, 0);
  std::vector<Eigen::Vector3f>& pc = pc_;
  std::vector<std::uint32_t>& valid = valid_;  // not a char type: no aliasing reloads
  const Eigen::Matrix3f R = T_camera_sensor_.linear().cast<float>();
  const Eigen::Vector3f t = T_camera_sensor_.translation().cast<float>();
  const float fx = static_cast<float>(camera_.fx), fy = static_cast<float>(camera_.fy);
  const float cx = static_cast<float>(camera_.cx), cy = static_cast<float>(camera_.cy);
  const float min_depth = static_cast<float>(options_.min_depth);
  const float inv_cell = 1.0f / static_cast<float>(options_.depth_cell);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      const float d = image.ranges[i];
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      ++stats.returns;
      valid[i] = 1;
      pc[i] = R * grid.point(r, c, d) + t;
      z_[i] = pc[i].z();
      if (z_[i] >= min_depth) {
        iz_[i] = 1.0f / z_[i];
        u_[i] = fx * pc[i].x() * iz_[i] + cx;
        v_[i] = fy * pc[i].y() * iz_[i] + cy;
        gu_[i] = (u_[i] + 0.5f) * inv_cell;
        gv_[i] = (v_[i] + 0.5f) * inv_cell;
      }
    }
  }
}

// The per-quad helpers are inline: called a few times per return, in this file only.

// Two returns on one surface (range/beam_grid.h); their depth slope in the image (camera
// depth per pixel) widens both returns' occlusion tolerance, as a cell's depth is taken at
// its centre.
inline bool RangeTexturer::joined(const QuadPass& pass, std::size_t a, std::size_t b, float alpha) {
  if (!pass.continuity.joined(pc_[a], pc_[b], pass.ranges[a], pass.ranges[b], alpha)) return false;
  const float min_depth = pass.min_depth;
  if (z_[a] >= min_depth && z_[b] >= min_depth) {
    const float du = u_[a] - u_[b], dv = v_[a] - v_[b];
    const float slope = std::abs(z_[a] - z_[b]) / std::max({1.0f, std::abs(du), std::abs(dv)});
    slope_[a] = std::max(slope_[a], slope);
    slope_[b] = std::max(slope_[b], slope);
  }
  valid_[a] |= 2;  // on a surface with a neighbour
  valid_[b] |= 2;
  return true;
}

// The quad of rows (ra, rb) between columns (ca, ca + 1) of row ra, which meet columns
// (cb0, cb1) of row rb; dphi the angle between the rows. Its triangles on one surface go
// into the z-buffer.
inline void RangeTexturer::draw_quad(const QuadPass& pass, int ra, int ca, int rb, int cb0, int cb1,
                                     float dphi) {
  const range::BeamGridView& grid = pass.grid;
  const int cols = grid.cols;
  const std::size_t a = static_cast<std::size_t>(ra) * cols + ca, b = a + 1;
  const std::size_t c = static_cast<std::size_t>(rb) * cols + cb0;
  const std::size_t d = static_cast<std::size_t>(rb) * cols + cb1;
  const float along = grid.beam_step[ca];
  const float across_a = std::abs(grid.sin_theta[ca]) * dphi;
  const float across_b = std::abs(grid.sin_theta[ca + 1]) * dphi;
  const float diagonal = std::max({along, across_a, across_b});
  const std::vector<std::uint32_t>& valid = valid_;
  const bool ab = valid[a] && valid[b] && joined(pass, a, b, along);
  const bool cd = valid[c] && valid[d] && joined(pass, c, d, along);
  const bool ac = valid[a] && valid[c] && joined(pass, a, c, across_a);
  const bool bd = valid[b] && valid[d] && joined(pass, b, d, across_b);
  const bool bc = valid[b] && valid[c] && joined(pass, b, c, diagonal);
  if (ab && ac && bc) draw(pass, a, b, c);
  if (bd && cd && bc) draw(pass, b, d, c);
}

inline void RangeTexturer::draw(const QuadPass& pass, std::size_t a, std::size_t b, std::size_t c) {
  const float min_depth = pass.min_depth;
  if (z_[a] < min_depth || z_[b] < min_depth || z_[c] < min_depth) return;
  rasterize(gu_[a], gv_[a], iz_[a], gu_[b], gv_[b], iz_[b], gu_[c], gv_[c], iz_[c]);
}

inline long RangeTexturer::cell_of(std::size_t i) const {
  const int x = floor_int(gu_[i]);
  const int y = floor_int(gv_[i]);
  if (x < 0 || y < 0 || x >= grid_w_ || y >= grid_h_) return -1;
  return static_cast<long>(y) * grid_w_ + x;
}

// The z-buffer: triangles of neighbouring returns on one surface (the rows' order and the
// half-turn seam), then the cell of every return joined to a neighbour.
void RangeTexturer::fill_depth_buffer(const range::RangeImage& image,
                                      const range::BeamGrid& beam_grid) {
  const int rows = image.rows, cols = image.cols;
  const QuadPass pass{beam_grid.view(), continuity_, image.ranges.data(),
                      static_cast<float>(options_.min_depth)};
  const range::BeamGridView& grid = pass.grid;
  for (int r = 0; r + 1 < rows; ++r) {
    const float dphi = std::abs(grid.row_step[r]);
    for (int c = 0; c + 1 < cols; ++c) draw_quad(pass, r, c, r + 1, c, c + 1, dphi);
  }
  if (grid.seam) {
    const float dphi = std::abs(grid.seam_step);
    for (int c = 0; c + 1 < cols; ++c)
      draw_quad(pass, rows - 1, c, 0, grid.mirrored(c), grid.mirrored(c) - 1, dphi);
  }
  const float min_depth = static_cast<float>(options_.min_depth);
  for (std::size_t i = 0; i < image.size(); ++i) {
    // A return without any neighbour on its surface (grazing, or a sliver) does not occlude:
    // its extent is unknown, and at grazing incidence it would hide its own surface.
    if (!(valid_[i] & 2) || z_[i] < min_depth) continue;
    const long at = cell_of(i);
    if (at >= 0) inv_depth_[at] = std::max(inv_depth_[at], iz_[i]);
  }
}

// Colours of the returns the camera sees: inside the image and not behind a nearer surface.
void RangeTexturer::colour_returns(range::RangeImage& image, const cv::Mat& camera_image,
                                   TextureStats& stats) {
  const float u_max = camera_.width - 0.5f, v_max = camera_.height - 0.5f;
  const float min_depth = static_cast<float>(options_.min_depth);
  const float cell = static_cast<float>(options_.depth_cell);
  const float tol = static_cast<float>(options_.depth_tolerance);
  const float tol_rel = static_cast<float>(options_.depth_tolerance_rel);
  for (std::size_t i = 0; i < image.size(); ++i) {
    if (!valid_[i]) continue;
    const float u = u_[i], v = v_[i];
    if (z_[i] < min_depth || !(u >= -0.5f && u <= u_max && v >= -0.5f && v <= v_max)) {
      ++stats.outside;
      continue;
    }
    const long at = cell_of(i);
    if (at >= 0 && z_[i] > 1.0f / inv_depth_[at] + tol + tol_rel * z_[i] + slope_[i] * cell) {
      ++stats.occluded;
      continue;
    }
    sample_colour(camera_image, u, v, &image.colours_rgb[3 * i]);
    image.colour_seen[i] = 1;
    ++stats.seen;
  }
}

TextureStats texture_range_image(range::RangeImage& image, const cv::Mat& camera_image,
                                 const PinholeCamera& camera,
                                 const Eigen::Isometry3d& T_camera_sensor,
                                 const TextureOptions& options) {
  RangeTexturer texturer(camera, T_camera_sensor, options);
  return texturer.texture(image, camera_image);
}

}  // namespace comap::slave
