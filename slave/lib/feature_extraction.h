#pragma once
// Geometric features (doors, fire extinguishers, ...) from a textured RoSi range image: the
// paper's Algorithm 1 (segmentation) and Algorithm 2 (classification), in three steps.
//
//  1. Region growing (range_region_growing.h): regions of one surface and one colour in the
//     image's beam grid, with a boundary ring that ends them where the colour crosses half
//     way; small regions are dropped.
//  2. Measurement (region_measurement.h): each region's plane, its side view rotated to the
//     front (edges in the plane's own frame, from the boundary returns), view angle,
//     distance, the surface around it and, when a model could use it, its fill.
//  3. Model fit (model_fit.h): Algorithm 1's checks of upright models (vertical, taller than
//     wide, not grazing: only the regions left are worth their texture, keep_feature_texture),
//     then each stored model in turn; the best model that passes everything makes a feature,
//     otherwise the region is rejected with the reason of the model that got furthest.
//
// Features are world-anchored (T_world_sensor): centre of the face seen, normal towards the
// sensor, corners top-left, top-right, bottom-right, bottom-left as seen from the sensor,
// size (width, height) and a confidence in 0..1 (1 = the model's size and colour exactly,
// all four edges observed): exp(-score / 2) * (0.6 + 0.1 * edges observed).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "feature_extraction_options.h"
#include "feature_model.h"
#include "model_fit.h"
#include "range/range_image.h"
#include "scan/scan_record.h"

namespace comap::slave {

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
