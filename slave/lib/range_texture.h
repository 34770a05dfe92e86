#pragma once
// Texture for a RoSi range image: the slave camera's image projected onto the returns.
//
// Every valid return p_sensor goes into the camera frame, p_camera = T_camera_sensor *
// p_sensor (OpenCV camera frame: x right, y down, z forward), and through the pinhole
// u = fx x / z + cx, v = fy y / z + cy (pixel centres at integer u, v; no distortion: give an
// undistorted image). The return takes the colour at (u, v), bilinear in the image averaged
// over `footprint` x `footprint` pixels (a return covers a few camera pixels; one pixel's
// sensor noise would make dark surfaces speckled), when
//   - it is in front of the camera (z >= min_depth) and inside the image (the bilinear
//     footprint is clamped at the border: -0.5 <= u <= width - 0.5, same for v), and
//   - the camera sees it: the camera sits beside the scanner, so a return may be hidden from
//     the camera by a nearer surface. A coarse z-buffer (cells of `depth_cell` pixels) is
//     rasterized from the scan itself: the triangles of neighbouring returns (the rows'
//     order, and the half-turn seam of range/beam_grid.h) that lie on one surface
//     (edge no longer than edge_factor * r * alpha + edge_noise, alpha the beam step) are
//     drawn with perspective-correct depth, and every return with a neighbour on its
//     surface also marks its own cell (a lone return, e.g. at grazing incidence, does not). A
//     return deeper than its cell's nearest depth by more than depth_tolerance +
//     depth_tolerance_rel * z + slope * depth_cell is occluded, slope being the depth change
//     per image pixel of its own surface (from its neighbours on that surface: a surface
//     seen obliquely changes depth within one cell).
// Surfaces the scanner does not see (beyond its fan, missing returns) cannot occlude.
//
// Convention. The range image stores colours as RGB triples (colours_rgb[3 i + 0] = red) and
// a mask colour_seen[i] (1 = the camera saw return i). A return the camera does not see, and
// a pixel without return, has colour_seen 0 and RGB (0, 0, 0): it keeps its intensity only,
// and consumers must look at the mask. The input image is an OpenCV cv::Mat in OpenCV's
// order: CV_8UC3 BGR (CV_8UC1 grey is accepted and gives R = G = B).
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/pinhole_camera.h"
#include "range/beam_grid.h"
#include "range/range_image.h"

namespace comap::slave {

struct TextureOptions {
  int footprint = 3;                  // colours averaged over footprint x footprint pixels
  int depth_cell = 2;                 // z-buffer cell size, pixels
  double min_depth = 0.05;            // metres: nearer points are behind the camera
  double depth_tolerance = 0.03;      // metres
  double depth_tolerance_rel = 0.02;  // of the return's depth
  double edge_factor = 3.0;           // surface continuity of z-buffer triangles
  double edge_noise = 0.02;           // metres
};

// What happened to the returns of one image.
struct TextureStats {
  int returns = 0;   // valid returns
  int seen = 0;      // coloured
  int outside = 0;   // behind the camera or outside the image
  int occluded = 0;  // hidden from the camera by a nearer surface
};

// Textures images one after another, keeping its z-buffer and per-image buffers.
class RangeTexturer {
 public:
  RangeTexturer(const camera::PinholeCamera& camera, const Eigen::Isometry3d& T_camera_sensor,
                const TextureOptions& options = {});

  // Fills image.colours_rgb and image.colour_seen from `camera_image` (CV_8UC3 BGR or
  // CV_8UC1, of the camera's size). Throws std::invalid_argument for an inconsistent image
  // or a camera image of the wrong type or size.
  TextureStats texture(range::RangeImage& image, const cv::Mat& camera_image);

  const camera::PinholeCamera& camera() const { return camera_; }
  const Eigen::Isometry3d& T_camera_sensor() const { return T_camera_sensor_; }

 private:
  void project_returns(range::RangeImage& image, const range::BeamGrid& grid, TextureStats& stats);
  void fill_depth_buffer(const range::RangeImage& image, const range::BeamGrid& grid);
  // What the z-buffer's quads read, as a local copy (in registers, not reloaded after the
  // stores into the per-pixel buffers).
  struct QuadPass {
    range::BeamGridView grid;
    range::EdgeContinuity continuity;
    const float* ranges;
    float min_depth;
  };
  void draw_quad(const QuadPass& pass, int ra, int ca, int rb, int cb0, int cb1, float dphi);
  bool joined(const QuadPass& pass, std::size_t a, std::size_t b, float alpha);
  void draw(const QuadPass& pass, std::size_t a, std::size_t b, std::size_t c);
  void rasterize(float u0, float v0, float iz0, float u1, float v1, float iz1, float u2, float v2,
                 float iz2);
  long cell_of(std::size_t i) const;  // z-buffer cell of return i, -1 outside
  void colour_returns(range::RangeImage& image, const cv::Mat& camera_image, TextureStats& stats);

  ::comap::camera::PinholeCamera camera_;  // qualified: camera() names the accessor here
  Eigen::Isometry3d T_camera_sensor_;
  TextureOptions options_;
  range::EdgeContinuity continuity_;  // of the z-buffer's triangles
  int grid_w_ = 0, grid_h_ = 0;
  std::vector<float> inv_depth_;      // per z-buffer cell: 1 / nearest depth (0 = empty)
  std::vector<float> u_, v_, z_;      // per pixel: projection and camera depth
  std::vector<float> iz_, gu_, gv_;   // per pixel: 1 / depth, z-buffer cell coordinates
  std::vector<float> slope_;          // per pixel: depth change per image pixel
  std::vector<Eigen::Vector3f> pc_;   // per pixel: point in the camera frame
  std::vector<std::uint32_t> valid_;  // per pixel: 1 a valid return, | 2 joined to a neighbour
  cv::Mat blurred_;                   // the camera image averaged over the footprint
};

// One image, one call.
TextureStats texture_range_image(range::RangeImage& image, const cv::Mat& camera_image,
                                 const camera::PinholeCamera& camera,
                                 const Eigen::Isometry3d& T_camera_sensor,
                                 const TextureOptions& options = {});

}  // namespace comap::slave
