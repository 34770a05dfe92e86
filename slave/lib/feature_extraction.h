#pragma once
// Geometric features (doors, fire extinguishers, ...) from a textured RoSi range image: the
// paper's Algorithm 1 (segmentation) and Algorithm 2 (classification).
//
// Algorithm 1, regions. Region growing on the colour registered to the range image
// (range_texture.h). A region starts at an unlabelled return the camera saw and takes a
// 4-neighbour in the range image grid (along the row, across rows, and across the half-turn
// seam, where the row after the last is the first one mirrored) when
//   - the two returns lie on one surface: |p_a - p_b| <= edge_factor * r * alpha +
//     edge_noise, alpha the angle between the beams (as in the row triangulation), so a
//     region does not leak across a depth jump;
//   - the return lies within plane_tolerance of the region's plane (refitted as the region
//     grows, from 30 returns on), so a region does not turn a corner onto a surface of like
//     colour (a grey door onto a grey floor);
//   - its colour is the region's: chromaticity within chroma_tolerance of the region's mean,
//     log brightness within brightness_step_tolerance of the local brightness along the
//     growth path (an exponential average, weight 1/4 per step: it follows light falling off
//     across a surface, strong at night, but a blended edge cannot be crossed in small steps)
//     and within brightness_tolerance of the mean (feature_model.h has the colour space);
//   - or, for a return the camera did not see (its view is narrower than the scanner's fan),
//     its laser intensity is within intensity_tolerance (log ratio) of the region's mean:
//     range + intensity carry a region on beyond the camera's view.
// After the growth, a boundary ring: a coloured return just outside, whose colour is a blend
// of both sides, joins the region when its colour is nearer the region's mean than that of
// the return beyond it (it is mostly covered by the region), so the region ends where the
// colour crosses half way. Regions of fewer than min_pixels returns, or of fewer than
// min_pixels / 2 coloured ones, are dropped.
//
// Measurement, the side view rotated to the front. A region's points get a least-squares
// plane, its normal turned towards the sensor; the view angle is the angle between that
// normal and the direction from the region to the sensor. The region is measured in the
// plane's own frame: v is the world's up projected into the plane, u = v x n is "right" as
// seen from the sensor. Each edge (left, right, bottom, top) is the median, over the
// region's boundary returns near that side, of the midpoint between the boundary return and
// the point where its outside neighbour's beam meets the plane (a sub-sample estimate: the
// true edge lies between the two). Not edges, and skipped: a one-return hole, a boundary
// against a nearer surface (an occluder), and against a return that neither colour nor
// intensity can test.
//
// Then, for upright models, a region is rejected if its plane is not vertical (max_tilt_deg),
// if it is wider than tall, or if it is seen too obliquely (max_view_angle_deg): only the
// regions left are worth their texture (keep_feature_texture).
//
// Algorithm 2, classification: each region is fitted to the stored models, in this order:
// colour; flatness (plane rms); fill (of the beams that meet the plane inside the measured
// rectangle, the share that hits the region: at least min_fill, so a door frame alone, a
// ring, is no door); for flush models (a door set into its wall) the surface beyond each of
// the left, right and top edges in the plane (at least min_flush_share of the returns just
// outside each side, and of the ones beyond those, within flush_tolerance: a door-sized,
// door-coloured cabinet stands out of the wall behind it); width and height within the
// model's size tolerance; height / width within its ratio threshold; distance within its
// range. The best model that passes everything makes a feature; otherwise the region is
// rejected with the reason of the model that got furthest.
//
// Features are world-anchored (T_world_sensor): centre of the face seen, normal towards the
// sensor, corners top-left, top-right, bottom-right, bottom-left as seen from the sensor,
// size (width, height) and a confidence in 0..1 (1 = the model's size and colour exactly,
// all four edges observed).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "feature_model.h"
#include "range/range_image.h"
#include "scan/scan_record.h"

namespace comap::slave {

struct FeatureExtractionOptions {
  float chroma_tolerance = 0.05f;           // region growing: to the region's mean chromaticity
  float brightness_step_tolerance = 0.15f;  // region growing: |ln| brightness ratio to the
                                            // local brightness along the growth path
  float brightness_tolerance = 0.8f;        // ... and to the region's mean
  float intensity_tolerance = 0.20f;  // ... where the camera did not see: |ln| intensity ratio
  float edge_factor = 3.0f;           // range continuity, as in the triangulation
  float edge_noise = 0.02f;           // metres
  double plane_tolerance = 0.06;      // region growing: distance to the region's plane, m
  int min_pixels = 20;                // smaller regions are dropped
  double max_tilt_deg = 15.0;         // upright models: plane normal within this of level
  double max_view_angle_deg = 70.0;   // plane normal vs viewing direction
  double min_fill = 0.75;             // share of its rectangle a region must cover
  double flush_tolerance = 0.10;      // flush models: surface around within this of the plane
  double min_flush_share = 0.5;       // ... for this share of the returns beyond each side
};

enum class RegionRejection : std::uint8_t {
  none,             // accepted
  not_upright,      // plane not vertical (Algorithm 1)
  wider_than_tall,  // (Algorithm 1)
  grazing_view,     // view angle above max_view_angle_deg (Algorithm 1)
  no_colour_match,  // no model has the region's colour
  not_planar,       // plane rms above the model's max_plane_rms
  hollow,           // the region covers less than min_fill of its rectangle (a frame)
  not_flush,        // a flush model (a door in its wall) standing out of its surroundings
  size,             // width or height outside the model's size tolerance
  ratio,            // height / width outside the model's ratio threshold
  distance,         // outside the model's accepted distances
};
const char* to_string(RegionRejection rejection);

// One region that reached measurement, accepted or not.
struct RegionReport {
  int label = -1;  // in FeatureExtraction::region_of_pixel
  int pixels = 0;
  int coloured = 0;  // of which the camera saw
  std::array<std::uint8_t, 3> mean_rgb{0, 0, 0};
  RegionRejection rejection = RegionRejection::none;
  std::string model;   // the model accepted, or the one that came closest ("" if none)
  std::string detail;  // what failed, with the numbers
  double width = 0.0, height = 0.0;  // in the plane frame, metres
  double distance = 0.0;             // sensor to centre, metres
  double view_angle = 0.0;           // rad
  double plane_rms = 0.0;            // metres
  double fill = 1.0;                 // share of its rectangle the region covers
  int edges_observed = 0;            // sides (of 4) measured from boundary returns
  int around = 0, around_flush = 0;  // returns outside the left/right/top edges; in the plane
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
};

struct FeatureExtraction {
  std::vector<scan::Feature> features;
  std::vector<RegionReport> accepted;  // one per feature, same order
  std::vector<RegionReport> rejected;
  std::vector<std::int32_t> region_of_pixel;  // rows*cols: region label, -1 for none
  int small_regions = 0;                      // regions dropped as too small
};

class FeatureExtractor {
 public:
  // Throws std::invalid_argument for an empty model list.
  FeatureExtractor(std::vector<FeatureModel> models, const FeatureExtractionOptions& options = {});

  // Features of one textured image (a range image without colours gives none). Throws
  // std::invalid_argument for an inconsistent image.
  FeatureExtraction extract(const range::RangeImage& image,
                            const Eigen::Isometry3d& T_world_sensor) const;

  const std::vector<FeatureModel>& models() const { return models_; }
  const FeatureExtractionOptions& options() const { return options_; }

 private:
  std::vector<FeatureModel> models_;
  FeatureExtractionOptions options_;
};

// "Texture only the accepted regions": keeps the camera colour of the returns of accepted
// regions and clears it (colour_seen 0, RGB 0) everywhere else. `result` must come from
// this image.
void keep_feature_texture(const FeatureExtraction& result, range::RangeImage& image);

}  // namespace comap::slave
