#include "landmark_mapper.h"

#include <map>

namespace comap::master {

LandmarkMapper::LandmarkMapper(landmarks::LandmarkExtractor extractor,
                               landmarks::LandmarkMapOptions options)
    : extractor_(std::move(extractor)), knowledge_(options) {}

std::vector<map::LandmarkPatch> LandmarkMapper::process(const camera::StereoFrame& frame) {
  const landmarks::LandmarkExtraction result = extractor_.extract(frame);
  std::vector<map::LandmarkPatch> changed;
  std::lock_guard<std::mutex> lock(mutex_);
  ++frames_;
  total_ms_ += result.timings.total;
  extraction_ms_ += result.timings.extraction();
  for (const auto& landmark : result.landmarks) {
    ++detections_;
    const auto update = knowledge_.add(landmark.observation(frame.stamp_ns));
    if (const auto* patch = knowledge_.find(update.id)) changed.push_back(*patch);
  }
  return changed;
}

std::vector<map::LandmarkPatch> LandmarkMapper::query(const std::string& landmark_class,
                                                      const std::optional<Eigen::Vector3d>& near,
                                                      double radius) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return knowledge_.query(landmark_class, near, radius);
}

nlohmann::json LandmarkMapper::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, int> per_class;
  for (const auto& p : knowledge_.patches()) ++per_class[p.landmark_class];
  return {{"frames", frames_},
          {"detections", detections_},
          {"patches", knowledge_.patches().size()},
          {"patches_per_class", per_class},
          {"ms_per_frame", frames_ ? total_ms_ / frames_ : 0.0},
          {"extraction_ms_per_frame", frames_ ? extraction_ms_ / frames_ : 0.0}};
}

}  // namespace comap::master
