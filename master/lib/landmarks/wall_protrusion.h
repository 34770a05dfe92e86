#pragma once
// A door is set in a wall: the wall on both sides of it lies at its depth. A box that
// stands out of the wall behind it (a cabinet, a locker) is not a door. The wall is the
// dense disparity's median in a strip beside each vertical side (past a gap of an eighth of
// the width, a fifth of the width wide, at least 6 px each, along the middle three fifths
// of the height); above the face the wall's weak texture and the ceiling make SGBM
// unreliable, so only the sides count.
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"
#include "landmarks/disparity_plane.h"

namespace comap::master::landmarks {

// True when the wall is seen on at least one side of `box` and every side seen lies more than
// `max_protrusion` metres behind the face's plane there.
bool protrudes_from_wall(const cv::Mat& disparity, const cv::Rect& box,
                         const DisparityPlane& face_plane, const camera::StereoCamera& camera,
                         double max_protrusion);

// An object mounted on a wall (an extinguisher) stands out of it by its own depth; a decal of
// its colour (a sign, a poster) does not. True when the wall is seen on both sides of `box`
// (the same strips) and both lie less than `min_standoff` metres behind the face's plane;
// false (nothing said) where a standoff of min_standoff at the face's depth makes less than
// `resolution_px` of disparity (semi-global matching's disparity beside an object's outline
// is that uncertain: a mounted extinguisher 4 m away looks flush).
bool flush_with_wall(const cv::Mat& disparity, const cv::Rect& box,
                     const DisparityPlane& face_plane, const camera::StereoCamera& camera,
                     double min_standoff, double resolution_px);

}  // namespace comap::master::landmarks
