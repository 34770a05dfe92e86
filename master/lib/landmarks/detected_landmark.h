#pragma once
// A landmark the extractor accepted: its class and score, where it is in the left image
// (box, corners, which sides were cut or hidden, its region's mask), and its 3D pose in the
// world (corners, centre, normal towards the camera, size), with what the landmark map
// takes of it as an observation.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "landmarks/disparity_plane.h"
#include "landmarks/landmark_map.h"

namespace comap::master::landmarks {

struct DetectedLandmark {
  std::string landmark_class;
  double score = 0.0;
  int region = -1;
  cv::Rect box_left;
  std::array<cv::Point2f, 4> corners_px{};    // TL, TR, BR, BL (left image)
  std::array<bool, 4> corner_detected{};      // refined by the corner detector
  std::array<bool, 4> corner_extrapolated{};  // completed from the model (clipped edge)
  // Sides (left, right, top, bottom) cut by the image border or hidden by a nearer surface.
  std::array<bool, 4> clipped{}, occluded{};
  std::array<Eigen::Vector3d, 4> corners_world{};
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitX();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // width, height (m)
  std::array<std::uint8_t, 3> colour_rgb{};
  double visibility_left = 0.0, visibility_right = 0.0;
  double distance = 0.0;           // left camera to centre (m)
  DisparityPlane disparity;        // of the region in the left image
  bool surroundings_used = false;  // the plane is its surroundings' (flush face)
  cv::Rect mask_roi;               // the region's mask (for re-running corner detectors)
  cv::Mat mask;                    // CV_8U of mask_roi's size

  // Weighted by 1 / distance^2 (at least 1 m), visible as the less seen of both images.
  LandmarkObservation observation(std::int64_t stamp_ns = 0) const;
};

}  // namespace comap::master::landmarks
