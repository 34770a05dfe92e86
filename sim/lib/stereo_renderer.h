#pragma once
// A simulated rectified stereo camera on the master robot: a colour pair of the World with
// ground truth for every landmark (door, fire extinguisher) the left camera sees, and robot
// poses that survey the landmarks.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera/pinhole_camera.h"
#include "camera_renderer.h"
#include "world.h"

namespace comap::sim {

// One landmark as the stereo pair sees it. Doors: the leaf face on the camera's side of the
// wall. Extinguishers: the silhouette rectangle (2 r x h) in the vertical plane through the
// cylinder's axis, square to the horizontal line of sight; centre_world is the middle of the
// axis, normal_world points horizontally from the axis towards the camera.
struct LandmarkTruth {
  std::string landmark_class;  // "door" or "fire_extinguisher"
  int element = -1;            // index of the door / extinguisher in the World
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitX();  // towards the viewer's side
  // Door leaf (or extinguisher silhouette rect): top-left, top-right, bottom-right,
  // bottom-left as seen by the camera (an upright camera: left/right by the horizontal view
  // direction).
  std::array<Eigen::Vector3d, 4> corners_world{};
  // The same projected into the left image (NaN for a corner behind the camera).
  std::array<Eigen::Vector2d, 4> corners_left_px{};
  std::array<Eigen::Vector2d, 4> corners_right_px{};
  // 2D boxes of the visible part: the pixels that see the door leaf or handle / the
  // extinguisher (empty when none does).
  cv::Rect box_left, box_right;
  // Fraction of the landmark's surface samples visible (in image, unoccluded).
  double visible_left = 0, visible_right = 0;
  // Fraction of the samples inside the image, occluded or not.
  double in_image_left = 0, in_image_right = 0;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // width, height in metres
  std::array<std::uint8_t, 3> colour_rgb{};        // the material's colour
  double distance = 0;                             // left camera centre to landmark centre, metres
};

struct StereoRig {
  // Both cameras, rectified (identical intrinsics, parallel axes).
  camera::PinholeCamera camera;
  double baseline = 0.12;  // right camera = left camera shifted +baseline along camera x
  // Default: 0.1 m forward, 1.2 m up, looking along robot x (camera z = robot x, camera
  // x = robot -y, camera y = robot -z).
  Eigen::Isometry3d T_robot_left = Eigen::Isometry3d::Identity();
  StereoRig();

  Eigen::Isometry3d T_left_right() const;  // translation (baseline, 0, 0)
};

struct RenderedStereo {
  cv::Mat left, right;  // CV_8UC3 BGR
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
  Lighting lighting = Lighting::day;
  // Every landmark at least partly visible (in image and unoccluded) in the left image.
  std::vector<LandmarkTruth> truth;
};

// Left and right images from derived seeds (sensor noise independent per camera).
RenderedStereo render_stereo(const World& world, const StereoRig& rig,
                             const Eigen::Isometry3d& T_world_robot, const RenderOptions& options,
                             std::uint64_t seed);

// Ground truth of every landmark at least partly visible in the left camera, without
// rendering (boxes come from projecting the visible surface samples instead of from pixels).
std::vector<LandmarkTruth> landmark_truth(const World& world, const StereoRig& rig,
                                          const Eigen::Isometry3d& T_world_left);

// Robot poses on the floor of the world, in free space, each looking at some landmark from
// 2-8 m at varied angles (up to ~50 deg off the landmark's normal), deterministic from seed.
// The robot's yaw points the left camera near the landmark (within ~10 deg), and at least a
// fifth of the landmark is visible; furniture may hide the rest.
std::vector<Eigen::Isometry3d> landmark_survey_poses(const World& world, int count,
                                                     std::uint64_t seed);

// Robot poses on the floor in free space, at random places and headings, from which the left
// camera sees no landmark at all (not even partly) and no surface closer than 1.5 m straight
// ahead: the frames that score false positives. Deterministic from seed; fewer than `count`
// when the world offers too few such views.
std::vector<Eigen::Isometry3d> landmark_free_poses(const World& world, int count,
                                                   std::uint64_t seed);

}  // namespace comap::sim
