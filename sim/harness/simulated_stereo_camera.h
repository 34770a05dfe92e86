#pragma once
// The master's simulated stereo camera: rectified pairs of a world rendered from landmark
// survey poses (stereo_renderer.h), alternating day and night, deterministic from the seed.
// comap-sim stereo-camera publishes them on comap/stereo as a camera driver would;
// comap-sim record-stereo logs them. The ground truth stays here, on the sim side.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "camera/stereo_frame.h"
#include "stereo_renderer.h"
#include "world.h"

namespace comap::sim {

class SimulatedStereoCamera {
 public:
  SimulatedStereoCamera(const World& world, int frames, std::uint64_t seed,
                        StereoRig rig = StereoRig());
  std::size_t frames() const { return poses_.size(); }

  struct Shot {
    RenderedStereo rendered;    // images, pose and the truth of what the left camera sees
    camera::StereoFrame frame;  // what the camera driver sends (no truth)
  };
  // The next frame, stamped `stamp_ns`; nullopt after the last.
  std::optional<Shot> next(std::int64_t stamp_ns);

 private:
  const World& world_;
  StereoRig rig_;
  std::vector<Eigen::Isometry3d> poses_;
  std::uint64_t seed_;
  std::size_t index_ = 0;
};

// The driver's frame of a rendered pair (camera model from the rig): what the master's
// extractor takes.
camera::StereoFrame stereo_frame_of(const RenderedStereo& rendered, const StereoRig& rig,
                                    std::uint32_t seq = 0, std::int64_t stamp_ns = 0);

// The truth of a frame as JSON (class, element, centre, normal, corners, size, visibility,
// distance per landmark): what stereo logs carry for evaluations, never for the master.
nlohmann::json truth_json(const std::vector<LandmarkTruth>& truth);

}  // namespace comap::sim
