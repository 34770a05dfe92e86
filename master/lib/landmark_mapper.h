#pragma once
// The master's landmark map from its own stereo camera: each frame goes through the
// extractor and every accepted landmark updates the landmark map (a patch per landmark,
// not a duplicate per sighting). Thread-safe: frames arrive on one thread, queries on another.
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "landmarks/landmark_extractor.h"
#include "landmarks/landmark_map.h"

namespace comap::master {

class LandmarkMapper {
 public:
  explicit LandmarkMapper(landmarks::LandmarkExtractor extractor,
                          landmarks::LandmarkMapOptions options = {});

  // Extracts the frame's landmarks and merges them; returns the patches it changed.
  std::vector<map::LandmarkPatch> process(const camera::StereoFrame& frame);

  std::vector<map::LandmarkPatch> query(const std::string& landmark_class,
                                        const std::optional<Eigen::Vector3d>& near,
                                        double radius) const;
  // Frames, detections, patches per class and the extraction time per frame.
  nlohmann::json stats() const;

 private:
  landmarks::LandmarkExtractor extractor_;
  mutable std::mutex mutex_;
  landmarks::LandmarkMap knowledge_;
  std::uint64_t frames_ = 0, detections_ = 0;
  double total_ms_ = 0, extraction_ms_ = 0;
};

}  // namespace comap::master
