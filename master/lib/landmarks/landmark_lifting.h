#pragma once
// Lifting an accepted landmark to 3D. A rectangle's (refined) image corners go onto its
// face's disparity plane; a door whose bottom or top edge is not seen (cut by the border or
// hidden) is completed from its class model: it stands on the floor (the middle of the
// learned bottom heights) and has the learned mean height, its upright side edges extended
// to those heights; its normal is its corners'. Every landmark's normal is turned towards
// the camera, its size is the mean of opposite sides, and corners, centre and normal go
// into the world frame.
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"
#include "landmarks/detected_landmark.h"
#include "landmarks/disparity_plane.h"
#include "landmarks/landmark_knowledge.h"

namespace comap::master::landmarks {

using Corners3d = std::array<Eigen::Vector3d, 4>;  // TL, TR, BR, BL

// Camera-frame corners of image corners on a disparity plane.
Corners3d corners_on_plane(const camera::StereoCamera& camera,
                           const std::array<cv::Point2f, 4>& corners_px,
                           const DisparityPlane& plane);

// Extends the side edges that run upright (downwards along them within 60 degrees of the
// vertical) to the model's bottom and top heights where those edges are unseen and fall
// short of them; `extrapolated` marks the corners moved.
void complete_from_model(const Eigen::Isometry3d& T_world_left, const ClassModel& model,
                         bool bottom_unseen, bool top_unseen, Corners3d& corners,
                         std::array<bool, 4>& extrapolated);

// The unit normal of the corners' plane, or `fallback` for a degenerate quadrilateral.
Eigen::Vector3d corners_normal(const Corners3d& corners, const Eigen::Vector3d& fallback);

// Fills the landmark's size, distance and world pose from its camera-frame corners and
// normal (turned towards the camera).
void place_landmark(const Corners3d& corners, Eigen::Vector3d normal,
                    const Eigen::Isometry3d& T_world_left, DetectedLandmark& lm);

}  // namespace comap::master::landmarks
