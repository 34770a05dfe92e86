#pragma once
// Does a door's face show its handle? Where the class model puts the lever (handle_height
// above the bottom edge, handle_inset in from a vertical edge, on the face's 3D corners)
// a window of 0.26 x 0.14 m is looked at, in the image, among the pixels inside the face's
// outline shrunk by 2.5 px: after a 3x3 mean (the lever is a few pixels thick, the noise,
// doubled at night, is per pixel) the pixels that stand out of the face's median colour
// (by three times the median deviation, and at least 30 / gain in summed |BGR|: a steel
// lever on a painted leaf can have the leaf's grey level, not its colour) must hold one
// compact, flat blob of at least 15 % of the lever's expected area. Columns standing out
// over most of the window's height (an edge or a fold through it) are dropped first, and an
// opening across 3 columns removes a thin vertical outline where it touches the lever.
//
// A door has its lever beside one of its two vertical edges: the handle is absent only when
// both places were looked at. A place is not looked at when its edge is unseen (cut by the
// border or hidden: the outline there is not the face's edge), when the lever would be
// thinner than 1.5 px times the gain (it could not stand out of the noise), when the window
// leaves the image, or when less than a third of it lies on the face.
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>

#include "camera/stereo_camera.h"
#include "landmarks/landmark_knowledge.h"

namespace comap::master::landmarks {

enum class HandleEvidence { seen, absent, unknown };

// `bgr` is the left image, `quad` the face's outline in it (TL, TR, BR, BL), `corners` the
// face's corners in the camera frame (bottom and top completed), `gain` the frame's
// exposure gain, `side_unseen` (left, right) whether each vertical edge is unseen.
HandleEvidence handle_evidence(const cv::Mat& bgr, const std::array<cv::Point2f, 4>& quad,
                               const std::array<Eigen::Vector3d, 4>& corners,
                               const camera::StereoCamera& camera, const ClassModel& model,
                               double gain, const std::array<bool, 2>& side_unseen);

// Why a door with this evidence is rejected, or null. `unseen` (left, right, top, bottom):
// sides cut by the border or hidden. Absent: no handle. Unknown with the bottom and one
// vertical edge unseen too: what is left of the face (a grey panel or a window cut by the
// border and hidden below) is too little to call it a door.
const char* handle_rejection(HandleEvidence evidence, const std::array<bool, 4>& unseen);

}  // namespace comap::master::landmarks
