#pragma once
// The beam grid of a RoSi range image: where each pixel's beam points, how far apart
// neighbouring beams are, and which pixels are neighbours, for every algorithm that walks the
// image as a surface (the row triangulation, the slave's texture z-buffer, the feature
// region growing).
//
// Beams. Column c is the fan angle theta_c, row r the rotation angle phi_r; the beam of
// pixel (r, c) points along (cos theta, sin theta cos phi, sin theta sin phi) in the sensor
// frame (range/range_image.h). Sines and cosines are taken once per column and once per row.
//
// Neighbours and the angle between their beams. Along a row, columns c and c + 1 are
// alpha = |theta_{c+1} - theta_c| apart; across rows, at fan angle theta, rows r and r + 1
// are alpha = |sin theta| * |phi_{r+1} - phi_r| apart (the beams sweep a circle of radius
// sin theta about the rotation axis).
//
// The half-turn seam. When the rows cover half a turn (the row after the last would be at
// phi_0 + pi, or phi_0 - pi for a turn the other way) and the fan is symmetric
// (theta_c = -theta_{cols-1-c}), the row after the last is the first row mirrored: beam
// (r_last + 1, c) is beam (0, cols - 1 - c). Both tests allow a quarter of a step, of the
// mean row step and of the smallest beam step: far above float rounding of the angles, far
// below a whole step (RoSi: 120 rows at 1.5 deg close within float rounding; the 3DTK scans
// cover 116 deg and their fan 0 .. 179.5 deg is not symmetric). The seam step is the angle
// from the last row to the mirrored first one, phi_0 +- pi - phi_last.
//
// Surface continuity. Two neighbouring returns lie on one surface when
//     |p_a - p_b| <= edge_factor * r * alpha + noise
// with r the larger of their ranges and alpha the angle between their beams: on a surface
// facing the sensor neighbouring points are r * alpha apart, a surface seen at incidence
// beta stretches that by 1 / cos beta, so edge_factor = 3 keeps surfaces up to ~70 deg from
// the beam and drops depth jumps; the noise term keeps close surfaces whose point spacing is
// below the range noise (row_triangulation.h has the triangulation's reading of it).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace comap::range {

struct RangeImage;

// The surface-continuity threshold above, one function for every caller.
struct EdgeContinuity {
  float edge_factor = 3.0f;  // allowed stretch of the point spacing (1 / cos of incidence)
  float noise = 0.02f;       // metres

  // The longest edge between two returns at `range` whose beams are `alpha` rad apart.
  float max_edge_length(float range, float alpha) const {
    return edge_factor * range * alpha + noise;
  }
  // Points a and b (ranges range_a, range_b) on one surface.
  bool joined(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float range_a, float range_b,
              float alpha) const {
    const float limit = max_edge_length(std::max(range_a, range_b), alpha);
    return (a - b).squaredNorm() <= limit * limit;
  }
};

// The grid's geometry as plain values and pointers into a BeamGrid's arrays (which must
// outlive it). A hot loop takes a local copy: its fields stay in registers, where the grid's
// own members would be reloaded after every store that the compiler cannot tell apart from
// them.
struct BeamGridView {
  int rows = 0, cols = 0;
  bool seam = false;
  float seam_step = 0.0f;
  const float* cos_theta = nullptr;
  const float* sin_theta = nullptr;
  const float* cos_phi = nullptr;
  const float* sin_phi = nullptr;
  const float* beam_step = nullptr;
  const float* row_step = nullptr;

  // The unit beam of pixel (r, c).
  Eigen::Vector3f direction(int r, int c) const {
    return {cos_theta[c], sin_theta[c] * cos_phi[r], sin_theta[c] * sin_phi[r]};
  }
  // The return at `range` on that beam, rounded as beam_point() (range * direction() may
  // differ in the last bit).
  Eigen::Vector3f point(int r, int c, float range) const {
    const float lateral = range * sin_theta[c];
    return {range * cos_theta[c], lateral * cos_phi[r], lateral * sin_phi[r]};
  }
  // The angle between the beams of rows r and r + 1 at column c.
  float across(int r, int c) const { return std::abs(sin_theta[c]) * std::abs(row_step[r]); }
  // The angle between the beams of the last row and the mirrored first one at column c.
  float across_seam(int c) const { return std::abs(sin_theta[c]) * std::abs(seam_step); }
  // The column that column c becomes across the seam.
  int mirrored(int c) const { return cols - 1 - c; }

  struct Neighbour {
    int index;    // r * cols + c
    float alpha;  // angle between the two beams
  };
  static constexpr int kMaxNeighbours = 5;
  // The 4-neighbours of (r, c) in the grid, across the seam too (the first and last rows
  // get a fifth); returns how many were written to `out`.
  int neighbours(int r, int c, Neighbour* out) const {
    int k = 0;
    const int i = r * cols + c;
    if (c > 0) out[k++] = {i - 1, beam_step[c - 1]};
    if (c + 1 < cols) out[k++] = {i + 1, beam_step[c]};
    const float s = std::abs(sin_theta[c]);
    if (r > 0) out[k++] = {i - cols, s * std::abs(row_step[r - 1])};
    if (r + 1 < rows) out[k++] = {i + cols, s * std::abs(row_step[r])};
    if (seam && r == 0) out[k++] = {(rows - 1) * cols + mirrored(c), s * std::abs(seam_step)};
    if (seam && r == rows - 1) out[k++] = {mirrored(c), s * std::abs(seam_step)};
    return k;
  }
  // The pixel beyond neighbour o of pixel i on their grid line: -1 past the border, and for
  // neighbours across the seam (the grid lines do not go on there).
  int beyond(int i, int o) const {
    const int ri = i / cols, ci = i % cols, ro = o / cols, co = o % cols;
    const int rb = 2 * ro - ri, cb = 2 * co - ci;
    if (std::abs(ro - ri) + std::abs(co - ci) != 1 || rb < 0 || rb >= rows || cb < 0 || cb >= cols)
      return -1;
    return rb * cols + cb;
  }
};

struct BeamGrid {
  int rows = 0, cols = 0;
  std::vector<float> cos_theta, sin_theta;  // per column
  std::vector<float> cos_phi, sin_phi;      // per row
  std::vector<float> beam_step;             // cols - 1: |theta_{c+1} - theta_c|
  std::vector<float> row_step;              // rows - 1: phi_{r+1} - phi_r (signed)
  bool seam = false;                        // the row after the last is the first mirrored
  float seam_step = 0.0f;                   // phi_0 +- pi - phi_last (signed), with the seam

  BeamGrid() = default;
  explicit BeamGrid(const RangeImage& image);  // rows, cols from its angles

  BeamGridView view() const {
    return {rows,
            cols,
            seam,
            seam_step,
            cos_theta.data(),
            sin_theta.data(),
            cos_phi.data(),
            sin_phi.data(),
            beam_step.data(),
            row_step.data()};
  }

  // As BeamGridView's.
  using Neighbour = BeamGridView::Neighbour;
  static constexpr int kMaxNeighbours = BeamGridView::kMaxNeighbours;
  Eigen::Vector3f direction(int r, int c) const { return view().direction(r, c); }
  Eigen::Vector3f point(int r, int c, float range) const { return view().point(r, c, range); }
  float across(int r, int c) const { return view().across(r, c); }
  float across_seam(int c) const { return view().across_seam(c); }
  int mirrored(int c) const { return cols - 1 - c; }
  int neighbours(int r, int c, Neighbour* out) const { return view().neighbours(r, c, out); }
  int beyond(int i, int o) const { return view().beyond(i, o); }
};

}  // namespace comap::range
