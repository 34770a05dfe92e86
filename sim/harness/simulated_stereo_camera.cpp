#include "simulated_stereo_camera.h"

namespace comap::sim {

camera::StereoFrame stereo_frame_of(const RenderedStereo& rendered, const StereoRig& rig,
                                    std::uint32_t seq, std::int64_t stamp_ns) {
  camera::StereoFrame frame;
  frame.left = rendered.left;
  frame.right = rendered.right;
  frame.camera = camera::StereoCamera(rig.camera, rig.baseline);
  frame.T_world_left = rendered.T_world_left;
  frame.stamp_ns = stamp_ns;
  frame.seq = seq;
  return frame;
}

nlohmann::json truth_json(const std::vector<LandmarkTruth>& truth) {
  nlohmann::json out = nlohmann::json::array();
  for (const LandmarkTruth& t : truth) {
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& c : t.corners_world) corners.push_back({c.x(), c.y(), c.z()});
    out.push_back({{"class", t.landmark_class},
                   {"element", t.element},
                   {"centre", {t.centre_world.x(), t.centre_world.y(), t.centre_world.z()}},
                   {"normal", {t.normal_world.x(), t.normal_world.y(), t.normal_world.z()}},
                   {"corners", corners},
                   {"size", {t.size.x(), t.size.y()}},
                   {"visible_left", t.visible_left},
                   {"visible_right", t.visible_right},
                   {"distance", t.distance}});
  }
  return out;
}

SimulatedStereoCamera::SimulatedStereoCamera(const World& world, int frames, std::uint64_t seed,
                                             StereoRig rig)
    : world_(world),
      rig_(std::move(rig)),
      poses_(landmark_survey_poses(world, frames, seed)),
      seed_(seed) {}

std::optional<SimulatedStereoCamera::Shot> SimulatedStereoCamera::next(std::int64_t stamp_ns) {
  if (index_ >= poses_.size()) return std::nullopt;
  const std::size_t i = index_++;
  RenderOptions options;
  options.lighting = i % 2 ? Lighting::night : Lighting::day;
  Shot shot;
  shot.rendered = render_stereo(world_, rig_, poses_[i], options, seed_ + i);
  shot.frame = stereo_frame_of(shot.rendered, rig_, static_cast<std::uint32_t>(i), stamp_ns);
  return shot;
}

}  // namespace comap::sim
