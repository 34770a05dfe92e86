#pragma once
// Algorithm 2 of the paper, the classification: a measured region (region_measurement.h)
// against the stored feature models (feature_model.h).
//
// First Algorithm 1's last checks, for upright models: a region is rejected if its plane is
// not vertical (max_tilt_deg), if it is wider than tall, or if it is seen too obliquely
// (max_view_angle_deg). Then, in this order: colour; flatness (plane rms); fill (at least
// min_fill, so a door frame alone, a ring, is no door); for flush models (a door set into
// its wall) the surface beyond each of the left, right and top edges (at least
// min_flush_share of the returns just outside each side with at least 3, in the plane: a
// door-sized, door-coloured cabinet stands out of the wall behind it); width and height
// within the model's size tolerance; height / width within its ratio threshold; distance
// within its range.
//
// Each model gets as far as it gets (its level: the checks passed) with a score, the
// normalized squared error of colour (and, from the size check on, of width and height).
// The best model is the one that got furthest, the lower score between equals, the first
// among those: it makes a feature when it passed everything, and otherwise names the
// region's rejection.
#include <cstdint>
#include <string>
#include <vector>

#include "feature_extraction_options.h"
#include "feature_model.h"
#include "region_measurement.h"

namespace comap::slave {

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

// How far one model got with a region.
struct ModelFit {
  int level = 0;  // checks passed (3: Algorithm 1's; 10: all)
  RegionRejection failure = RegionRejection::none;
  std::string detail;  // "model: what failed, with the numbers"
  double score = 0.0;  // normalized squared error (lower is better)
};

ModelFit fit_model(const FeatureModel& model, const RegionMeasurement& region,
                   const FeatureExtractionOptions& options);

struct ModelChoice {
  int model = -1;  // index of the best model
  ModelFit fit;
};
// The best of `models` (not empty) for the region.
ModelChoice best_model(const std::vector<FeatureModel>& models, const RegionMeasurement& region,
                       const FeatureExtractionOptions& options);

// Whether the fill can decide anything: some model would take the region past Algorithm 1's
// checks of tilt and shape (the fill is the costly measurement).
bool fill_matters(const std::vector<FeatureModel>& models, const RegionMeasurement& region,
                  const FeatureExtractionOptions& options);

}  // namespace comap::slave
