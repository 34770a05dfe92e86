#pragma once
// The master's landmark map (the feature map slaves localize on): every landmark is one patch
// (world position, corners, colour, size, class, how visible it was, how often it was seen). A new
// observation updates the matching patch (same class, centre within the gate) by a weighted
// running mean instead of adding a duplicate. Queries by class and by distance to a point.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "map/landmark.h"

namespace comap::master::landmarks {

struct LandmarkObservation {
  std::string landmark_class;                         // "door" | "fire_extinguisher"
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // world, unit, towards the viewer
  std::array<Eigen::Vector3d, 4> corners{};           // world; TL, TR, BR, BL as seen
  Eigen::Vector2d size = Eigen::Vector2d::Zero();     // width, height (m)
  std::array<std::uint8_t, 3> colour_rgb{};
  double visibility = 1.0;  // share of the landmark seen in both images, 0..1
  double weight = 1.0;      // > 0; e.g. 1 / distance^2 for stereo
  std::int64_t stamp_ns = 0;
};

struct LandmarkMapOptions {
  double min_gate = 0.35;           // metres
  double gate_size_fraction = 0.3;  // gate = max(min_gate, fraction * largest size)
};

class LandmarkMap {
 public:
  explicit LandmarkMap(LandmarkMapOptions options = {}) : options_(options) {}

  struct Update {
    std::uint32_t id = 0;
    bool created = false;
  };
  Update add(const LandmarkObservation& observation);

  const std::vector<map::LandmarkPatch>& patches() const { return patches_; }
  const map::LandmarkPatch* find(std::uint32_t id) const;
  // Patches of `landmark_class` (empty: any) whose centre lies within `radius` of `near`
  // (when given), nearest first when `near` is given, else by id.
  std::vector<map::LandmarkPatch> query(const std::string& landmark_class = {},
                                        const std::optional<Eigen::Vector3d>& near = std::nullopt,
                                        double radius = 0.0) const;

 private:
  LandmarkMapOptions options_;
  std::vector<map::LandmarkPatch> patches_;
  std::uint32_t next_id_ = 1;
};

nlohmann::json to_json(const map::LandmarkPatch& patch);
nlohmann::json to_json(const std::vector<map::LandmarkPatch>& patches);

}  // namespace comap::master::landmarks
