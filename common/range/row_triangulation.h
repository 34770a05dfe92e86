#pragma once
// The paper's row-ordered triangulation of a RoSi range image.
//
// Neighbouring pixels are joined in the order the sensor took them, with no general-purpose
// triangulation: for rows L, L+1 (two successive 2D scan lines) and beams i, i+1 the quad
// gives the triangle (L,i) (L,i+1) (L+1,i) and its complement (L,i+1) (L+1,i+1) (L+1,i).
//
// Orientation. In the quad, the first triangle's normal (b-a) x (c-a) points along
// sin(theta) * dtheta * dphi times the beam direction, i.e. away from the sensor on one side
// of the rotation axis and towards it on the other. Where it would point away (for the RoSi
// image: past the middle beam, theta > 0) the vertex order is exchanged, so every triangle
// and every vertex normal faces the sensor.
//
// Which triangles are kept. Every edge between two neighbouring pixels must satisfy
//     |p_a - p_b| <= edge_factor * r * alpha + noise_factor * range_noise
// with r the larger of the two ranges and alpha the angle between the two beams: dtheta
// along a row, |sin theta| * dphi across rows, the larger of both on the quad diagonal (so no
// edge is longer than edge_factor times the larger point spacing, plus the noise term).
// On a surface facing the sensor the points are r * alpha apart; a surface seen at incidence
// angle beta stretches that by 1 / cos(beta), so edge_factor = 3 keeps surfaces up to
// acos(1/3) = 70.5 deg from the beam (up to ~76 deg where the slope runs oblique to the grid)
// and drops grazing ones and edges across depth jumps (which look like surfaces seen almost
// edge-on). The noise term keeps close surfaces whose point spacing is below the range noise;
// there (RoSi: below ~1 m along a row) it also lets steeper surfaces through, up to ~82 deg. A
// triangle with a missing or invalid corner (range 0, negative, NaN) is never made.
//
// The rotation axis. All rows meet at theta = 0 (and theta = pi). A beam on the axis
// (|sin theta| below a quarter of the beam step) is the same ray in every row: its returns in
// successive rows that agree within the noise term become one shared vertex, and the
// triangle of a quad that would have two corners on the axis (zero or sliver area) is never
// made, so the axis is the apex of a fan of well-formed triangles. When no beam lies on the
// axis (the RoSi's 400 beams straddle it at +-0.125 deg) a virtual axis column is inserted
// between the two straddling beams, its range the mean of theirs when they agree within the
// edge threshold, so the fan has an apex instead of 2 x rows overlapping triangles spanning
// the axis. When the rows cover a half turn (the next row after the last one would be the
// first row mirrored) and the fan is symmetric (the seam of range/beam_grid.h), the last row
// is joined to the mirrored first row, closing the 1-row gap of the half turn.
//
// Vertices are in the sensor frame of the image (range/range_image.h); colours are grey
// from the intensities when the image has them, else empty. An axis vertex takes the grey of
// the row that started it; a virtual one the mean grey of the straddling beams that returned
// (a missing beam's intensity is no colour).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mesh/mesh.h"
#include "range/beam_grid.h"
#include "range/range_image.h"

namespace comap::range {

struct TriangulationOptions {
  float edge_factor = 3.0f;     // k: allowed stretch of the point spacing (1/cos of incidence)
  float range_noise = 0.005f;   // 1 sigma range noise, metres (RoSi: 5 mm)
  float noise_factor = 4.0f;    // c: noise term of the threshold, in sigmas
  bool close_half_turn = true;  // join the last row to the mirrored first one when they meet
};

// The surface-continuity threshold of the triangulation (range/beam_grid.h): the noise term
// is noise_factor range noise sigmas.
inline EdgeContinuity edge_continuity(const TriangulationOptions& options) {
  return {options.edge_factor, options.noise_factor * options.range_noise};
}

// The longest edge allowed between two points at range `range` whose beams are
// `beam_angle` radians apart.
inline float max_edge_length(const TriangulationOptions& options, float range, float beam_angle) {
  return edge_continuity(options).max_edge_length(range, beam_angle);
}

// A vertex of the virtual axis column: the pixels of the two straddling beams in the row
// that made it (row-major, as vertex_of_pixel), -1 for a beam that did not return.
struct VirtualApex {
  std::int32_t vertex;
  std::array<std::int32_t, 2> pixels;
};

// Triangulates images one after another, keeping its working memory (and the per-row and
// per-column trigonometry while the image angles stay the same) from scan to scan. Works
// row pair by row pair in structure-of-arrays buffers of two rows, so the edge tests and the
// face normals vectorize and everything but the output stays in cache.
class RowTriangulator {
 public:
  explicit RowTriangulator(const TriangulationOptions& options = {});
  ~RowTriangulator();
  RowTriangulator(RowTriangulator&&) noexcept;
  RowTriangulator& operator=(RowTriangulator&&) noexcept;

  // Triangulates `image` into `mesh`, reusing the capacity of both (throws
  // std::invalid_argument if the image is not consistent).
  void triangulate(const range::RangeImage& image, mesh::Mesh& mesh);

  // The vertex of each pixel of the last image (rows*cols, row-major), -1 for a missing
  // return. Returns of the beam on the rotation axis may share a vertex.
  const std::vector<std::int32_t>& vertex_of_pixel() const;
  // The vertices of the virtual axis column of the last image (they are no pixel's).
  const std::vector<VirtualApex>& virtual_apices() const;
  const TriangulationOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One image into a new mesh.
mesh::Mesh triangulate_rows(const range::RangeImage& image,
                            const TriangulationOptions& options = {});

}  // namespace comap::range
