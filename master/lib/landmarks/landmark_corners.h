#pragma once
// Corner refinement of an accepted rectangle: the corners of its region's quadrilateral
// (mask_quad.h) are replaced by corners a detector (sojka_corners.h) finds inside the
// region's mask dilated by 3 px, each by the nearest within the gate max(corner_gate_px,
// corner_gate_fraction times the box's smaller side). A quadrilateral corner on the image
// border (within 2 px) is the border's, not the landmark's, and is kept.
#include <array>
#include <opencv2/core.hpp>

#include "landmarks/detected_landmark.h"
#include "landmarks/landmark_extractor_options.h"
#include "landmarks/sojka_corners.h"

namespace comap::master::landmarks {

// The four corners of a detected landmark as `method` finds them inside its region.
// `detected` says which were found. Pixels of the left image.
std::array<cv::Point2f, 4> landmark_corners(const cv::Mat& left_grey, const DetectedLandmark& lm,
                                            CornerMethod method,
                                            const LandmarkExtractorOptions& options,
                                            std::array<bool, 4>* detected);

}  // namespace comap::master::landmarks
