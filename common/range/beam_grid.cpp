#include "range/beam_grid.h"

#include "range/range_image.h"

namespace comap::range {
namespace {

// A quarter of a step: the tolerance of both half-turn tests (beam_grid.h).
constexpr double kSeamTolerance = 0.25;

// The smallest step between neighbouring columns (0 for fewer than two).
float smallest(const std::vector<float>& steps) {
  return steps.empty() ? 0.0f : *std::min_element(steps.begin(), steps.end());
}

// The rows cover half a turn and the fan is symmetric (beam_grid.h); `step` receives the
// angle from the last row to the mirrored first one.
bool closes_half_turn(const std::vector<float>& theta, const std::vector<float>& phi,
                      float min_beam_step, float* step) {
  const std::size_t rows = phi.size(), cols = theta.size();
  if (rows < 2 || cols < 2) return false;
  const double turn = (static_cast<double>(phi[rows - 1]) - phi[0]) / static_cast<double>(rows - 1);
  if (!(std::abs(turn) > 0.0)) return false;
  const double gap = phi[0] + std::copysign(M_PI, turn) - phi[rows - 1];
  if (!(std::abs(gap - turn) <= kSeamTolerance * std::abs(turn))) return false;
  for (std::size_t c = 0; c < cols; ++c)
    if (!(std::abs(theta[c] + theta[cols - 1 - c]) <= kSeamTolerance * min_beam_step)) return false;
  *step = static_cast<float>(gap);
  return true;
}

}  // namespace

BeamGrid::BeamGrid(const RangeImage& image)
    : rows(static_cast<int>(image.row_angles.size())),
      cols(static_cast<int>(image.beam_angles.size())) {
  const std::vector<float>& theta = image.beam_angles;
  const std::vector<float>& phi = image.row_angles;
  cos_theta.resize(cols);
  sin_theta.resize(cols);
  for (int c = 0; c < cols; ++c) {
    cos_theta[c] = std::cos(theta[c]);
    sin_theta[c] = std::sin(theta[c]);
  }
  cos_phi.resize(rows);
  sin_phi.resize(rows);
  for (int r = 0; r < rows; ++r) {
    cos_phi[r] = std::cos(phi[r]);
    sin_phi[r] = std::sin(phi[r]);
  }
  for (int c = 0; c + 1 < cols; ++c) beam_step.push_back(std::abs(theta[c + 1] - theta[c]));
  for (int r = 0; r + 1 < rows; ++r) row_step.push_back(phi[r + 1] - phi[r]);
  seam = closes_half_turn(theta, phi, smallest(beam_step), &seam_step);
}

}  // namespace comap::range
