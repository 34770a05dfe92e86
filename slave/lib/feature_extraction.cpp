#include "feature_extraction.h"

#include <cmath>
#include <stdexcept>

#include "range_region_growing.h"
#include "region_measurement.h"

namespace comap::slave {
namespace {

RegionReport report_of(int id, const RangeRegion& region, const RegionMeasurement& s,
                       const ModelChoice& choice, const std::vector<FeatureModel>& models,
                       const Eigen::Isometry3d& T_world_sensor) {
  RegionReport report;
  report.label = id;
  report.pixels = region.size();
  report.coloured = region.coloured;
  report.mean_rgb = s.mean_rgb;
  report.rejection = choice.fit.failure;
  report.detail = choice.fit.detail;
  report.model = choice.fit.level > 3 ? models[choice.model].name : std::string();
  report.width = s.width();
  report.height = s.height();
  report.distance = s.distance;
  report.view_angle = s.view_angle;
  report.plane_rms = s.rms;
  report.fill = s.fill;
  report.edges_observed = s.edges_observed;
  report.around = s.around[0] + s.around[1] + s.around[3];
  report.around_flush = s.around_flush[0] + s.around_flush[1] + s.around_flush[3];
  report.centre_world = T_world_sensor * s.centre();
  return report;
}

scan::Feature feature_of(const FeatureModel& model, const RegionMeasurement& s, const ModelFit& fit,
                         const Eigen::Isometry3d& T_world_sensor) {
  scan::Feature f;
  f.feature_class = model.feature_class;
  f.centre = T_world_sensor * s.centre();
  f.normal = T_world_sensor.linear() * s.n;
  f.corners = {T_world_sensor * s.at(s.left, s.top), T_world_sensor * s.at(s.right, s.top),
               T_world_sensor * s.at(s.right, s.bottom), T_world_sensor * s.at(s.left, s.bottom)};
  f.size = {s.width(), s.height()};
  f.confidence = static_cast<float>(std::exp(-0.5 * fit.score) * (0.6 + 0.1 * s.edges_observed));
  return f;
}

}  // namespace

FeatureExtractor::FeatureExtractor(std::vector<FeatureModel> models,
                                   const FeatureExtractionOptions& options)
    : models_(std::move(models)), options_(options) {
  if (models_.empty()) throw std::invalid_argument("FeatureExtractor: no feature models");
}

FeatureExtraction FeatureExtractor::extract(const range::RangeImage& image,
                                            const Eigen::Isometry3d& T_world_sensor) const {
  if (!image.is_consistent())
    throw std::invalid_argument("FeatureExtractor: range image sizes are inconsistent");
  FeatureExtraction result;
  if (image.colours_rgb.empty()) {
    result.region_of_pixel.assign(image.size(), -1);
    return result;
  }
  const TexturedReturns returns(image, options_.continuity());
  RangeRegions regions = grow_range_regions(returns, options_);  // Algorithm 1
  result.small_regions = regions.dropped;
  const Eigen::Vector3d up = T_world_sensor.linear().transpose() * Eigen::Vector3d::UnitZ();
  RegionMeasurer measurer(returns, regions, options_);
  for (int id = 0; id < static_cast<int>(regions.regions.size()); ++id) {
    const RangeRegion& region = regions.regions[id];
    if (region.dropped) continue;
    RegionMeasurement s = measurer.measure(id, up);
    if (fill_matters(models_, s, options_)) s.fill = measurer.fill(id, s);
    const ModelChoice choice = best_model(models_, s, options_);  // Algorithm 2
    RegionReport report = report_of(id, region, s, choice, models_, T_world_sensor);
    if (choice.fit.failure != RegionRejection::none) {
      result.rejected.push_back(std::move(report));
      continue;
    }
    result.features.push_back(feature_of(models_[choice.model], s, choice.fit, T_world_sensor));
    result.accepted.push_back(std::move(report));
  }
  result.region_of_pixel = std::move(regions.label);
  return result;
}

void keep_feature_texture(const FeatureExtraction& result, range::RangeImage& image) {
  if (image.colour_seen.empty()) return;
  if (result.region_of_pixel.size() != image.size())
    throw std::invalid_argument("keep_feature_texture: result is not of this image");
  std::vector<std::uint8_t> accepted;
  for (const RegionReport& r : result.accepted) {
    if (r.label >= static_cast<int>(accepted.size())) accepted.resize(r.label + 1, 0);
    accepted[r.label] = 1;
  }
  for (std::size_t i = 0; i < image.size(); ++i) {
    const int l = result.region_of_pixel[i];
    if (l >= 0 && l < static_cast<int>(accepted.size()) && accepted[l]) continue;
    image.colour_seen[i] = 0;
    image.colours_rgb[3 * i] = image.colours_rgb[3 * i + 1] = image.colours_rgb[3 * i + 2] = 0;
  }
}

}  // namespace comap::slave
