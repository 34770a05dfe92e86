#pragma once
// Algorithm 1 of the paper, the segmentation: regions of one surface and one colour in a
// textured RoSi range image (range_texture.h), grown in the image's beam grid.
//
// Growth. A region starts at an unlabelled return the camera saw and takes a 4-neighbour in
// the beam grid (along the row, across rows, and across the half-turn seam, where the row
// after the last is the first one mirrored: range/beam_grid.h) when
//   - the two returns lie on one surface: |p_a - p_b| <= edge_factor * r * alpha +
//     edge_noise, alpha the angle between the beams (the continuity of range/beam_grid.h, as
//     in the row triangulation), so a region does not leak across a depth jump;
//   - the return lies within plane_tolerance of the region's plane (refitted as the region
//     grows, from 30 returns on, at every 1.5x), so a region does not turn a corner onto a
//     surface of like colour (a grey door onto a grey floor);
//   - its colour is the region's: chromaticity within chroma_tolerance of the region's mean,
//     log brightness within brightness_step_tolerance of the local brightness along the
//     growth path (an exponential average, weight 1/4 per step: it follows light falling off
//     across a surface, strong at night, but a blended edge cannot be crossed in small steps)
//     and within brightness_tolerance of the mean (feature_model.h has the colour space);
//   - or, for a return the camera did not see (its view is narrower than the scanner's fan),
//     its laser intensity is within intensity_tolerance (log ratio) of the region's mean:
//     range + intensity carry a region on beyond the camera's view.
//
// The boundary ring. A coloured return just outside, whose colour is a blend of both sides,
// joins the region when its colour is nearer the region's mean than that of the return
// beyond it on the same grid line (it is then mostly covered by the region), or when the
// region goes on beyond it (a hole of one return), so the region ends where the colour
// crosses half way, not one blended return inside.
//
// The drop. Regions of fewer than min_pixels returns, or of fewer than min_pixels / 2
// coloured ones, are dropped: their returns go back to no region (label -1), their numbers
// stay taken so that the labels of the others do not depend on them.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "feature_extraction_options.h"
#include "feature_model.h"
#include "range/beam_grid.h"
#include "range/range_image.h"

namespace comap::slave {

// The returns of a textured image as the segmentation and the measurement see them. Keeps a
// reference to the image.
struct TexturedReturns {
  const range::RangeImage& image;
  range::BeamGrid grid;
  range::EdgeContinuity continuity;
  bool with_intensity = false;
  std::vector<Eigen::Vector3f> points;    // sensor frame, range * beam direction (0: none)
  std::vector<std::uint8_t> valid, seen;  // a return; one the camera saw
  std::vector<RobustColour> colour;       // of the seen returns (feature_model.h)

  // Throws std::invalid_argument for an image without colours.
  TexturedReturns(const range::RangeImage& image, const range::EdgeContinuity& continuity);

  // Returns a and b, neighbours alpha rad apart, lie on one surface.
  bool joined(int a, int b, float alpha) const {
    return continuity.joined(points[a], points[b], image.ranges[a], image.ranges[b], alpha);
  }
};

struct RangeRegion {
  int begin = 0, end = 0;  // its returns: RangeRegions::order[begin, end)
  int coloured = 0;        // of which the camera saw
  bool dropped = false;    // too small: its returns are unlabelled
  int size() const { return end - begin; }
};

struct RangeRegions {
  std::vector<std::int32_t> label;  // rows*cols: region of each return, -1 for none
  std::vector<int> order;           // the returns region by region, each in growth order
  std::vector<RangeRegion> regions;
  std::vector<std::uint32_t> core;  // 1: a coloured return grown by colour (not a ring
                                    // blend); not a char type, whose stores alias everything
  int dropped = 0;
};

RangeRegions grow_range_regions(const TexturedReturns& returns,
                                const FeatureExtractionOptions& options);

}  // namespace comap::slave
