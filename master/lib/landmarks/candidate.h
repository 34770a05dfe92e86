#pragma once
// A region measured in 3D, the classifier's input: its image-level facts (box, mean colour,
// fill), which sides are cut by the image border or hidden by a nearer surface, its stereo
// (region_stereo.h), its outline quadrilateral, and its 3D measurement under both shape
// models: `planar` takes the region for a flat face on its disparity plane (a door),
// `upright` for the silhouette of an upright body in the vertical plane square to the line
// of sight through its centre (a cylinder).
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"
#include "landmarks/landmark_knowledge.h"
#include "landmarks/region_stereo.h"

namespace comap::master::landmarks {

// A region's 3D measurement under one shape model (left camera frame).
struct Measurement {
  std::array<Eigen::Vector3d, 4> corners_camera{};  // TL, TR, BR, BL
  Eigen::Vector3d centre_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_camera = -Eigen::Vector3d::UnitZ();  // towards the camera
  Eigen::Vector2d size = Eigen::Vector2d::Zero();             // width, height (m)
  double bottom_height = 0.0, top_height = 0.0;               // world z of the bottom and top edges
  double view_angle = 0.0;      // radians between the normal and the line of sight
  double normal_world_z = 0.0;  // vertical component of the normal (0: an upright face)
};

struct Candidate {
  int region = -1;
  cv::Rect box;
  cv::Vec3f mean_hsv;
  float fill = 0.0f;
  bool clipped_left = false, clipped_right = false, clipped_top = false, clipped_bottom = false;
  // A nearer surface borders the region on that side (dense stereo): the region's outline
  // there is the occluder's, not the landmark's.
  bool occluded_left = false, occluded_right = false, occluded_top = false, occluded_bottom = false;
  bool bottom_unseen() const { return clipped_bottom || occluded_bottom; }
  bool top_unseen() const { return clipped_top || occluded_top; }
  RegionStereo stereo;
  // The plane a flat face lies on: its surroundings' when they agree, else its outline's.
  const DisparityPlane& face_plane() const {
    return stereo.surround_ok ? stereo.surround_plane : stereo.plane;
  }
  std::array<cv::Point2f, 4> quad_px{};  // TL, TR, BR, BL
  std::array<double, 4> outline_off{};   // left, right, top, bottom: share off the side's line
  Measurement planar, upright;
  const Measurement& measurement(Shape shape) const {
    return shape == Shape::rectangle ? planar : upright;
  }
};

// Fills both measurements from the candidate's quad_px and stereo plane: the planar one's
// corners on face_plane(), the upright one's in the vertical plane through the centre (on
// the outline's plane) square to the line of sight.
void measure(const camera::StereoCamera& camera, const Eigen::Isometry3d& T_world_left,
             Candidate& c);

}  // namespace comap::master::landmarks
