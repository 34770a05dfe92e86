#pragma once
// Ray-cast colour and depth images of a World through a camera::PinholeCamera: Lambert shading with
// ambient from the surface materials, day or night lighting, procedural world-anchored
// textures (so that a stereo pair sees the same texture), window and poster decals, and
// seeded gaussian sensor noise.
//
// Lighting: by day a bright hemispherical ambient, a soft key light from above and every
// ceiling lamp panel lit; by night a dim ambient and a few ceiling lamps (a sparse subset of
// the same panels) whose light, warm in tint, falls off with distance and stays inside the
// room (full-height walls stop it), with twice the sensor noise. Lamp panels sit on a
// regular grid over the footprint (about 3.5 m apart), derived from the world, so both
// lighting modes are pure functions of the world. Windows glow by day and are dark by night.
// No shadows other than walls stopping lamp light. One ray per pixel through its centre,
// and pixels beside an outline averaged over sub-pixel rays (area sampling, as a sensor
// integrates), then mild vignetting, a slight optical blur (3x3, sigma 0.55 px) and the noise.
// Textures: plaster blotches and stipple with a dark skirting board on walls, 0.5 m carpet tiles,
// 0.6 m ceiling tiles, faint grain on furniture and door leaves.
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "world.h"

namespace comap::sim {

enum class Lighting { day, night };
const char* to_string(Lighting lighting);

struct RenderOptions {
  Lighting lighting = Lighting::day;
  double noise_sigma = 2.0;  // grey levels of sensor noise per channel (x2 at night)
  bool textures = true;      // procedural wall/floor texture
  // Sub-pixel rays per axis (n x n) for pixels beside an outline; 1: one ray per pixel.
  int edge_samples = 4;
};

// Ray-casts one colour image (CV_8UC3, BGR) of the world; deterministic from seed.
cv::Mat render_image(const World& world, const camera::PinholeCamera& camera,
                     const Eigen::Isometry3d& T_world_camera, const RenderOptions& options,
                     std::uint64_t seed);

// Depth along z in metres (CV_32F, 0 where nothing is hit within max_range).
cv::Mat render_depth(const World& world, const camera::PinholeCamera& camera,
                     const Eigen::Isometry3d& T_world_camera, double max_range = 20.0);

// Per-pixel identity of the surface seen: 0 for nothing, else surface_label(kind, element)
// or, on a poster/window, decal_label(decal index).
inline std::int32_t surface_label(SurfaceKind kind, int element) {
  return ((static_cast<std::int32_t>(kind) + 1) << 20) | (element + 1);
}
inline std::int32_t decal_label(int decal) { return (0x7f << 20) | (decal + 1); }

// Everything one ray-cast pass gives at once (one trace per pixel for all three images).
struct RenderedView {
  cv::Mat image;   // CV_8UC3 BGR, as render_image
  cv::Mat depth;   // CV_32F, as render_depth (empty unless asked for)
  cv::Mat labels;  // CV_32S, surface_label / decal_label, 0 where nothing is hit (likewise)
};
// Which of depth and labels to fill (the image always is); skipping saves memory traffic.
struct ViewParts {
  bool depth = true;
  bool labels = true;
};
RenderedView render_view(const World& world, const camera::PinholeCamera& camera,
                         const Eigen::Isometry3d& T_world_camera, const RenderOptions& options,
                         std::uint64_t seed, double max_range = 20.0, ViewParts parts = {});

}  // namespace comap::sim
