#pragma once
// The master's stereo landmark extractor. A pure function of its input; timings per stage
// come with the result. Per frame:
//
// 1. Pre-processing (preprocess.h) of the left image, and the right image in grey.
// 2. Optionally, dense stereo (dense_stereo.h) over the whole frame, the context for
//    occlusion and for telling doors from free-standing boxes, and the floor fitted in it
//    (floor_from_stereo.h): gravity and the camera's height from the stereo data.
// 3. Multi-level region growing (region_growing.h).
// 4. Per region that could be any class (classifier.h, plausible_region):
//    a. measurement (candidate_measurement.h): clipped sides, region stereo
//       (region_stereo.h), the outline's quadrilateral measured in 3D under both shape
//       models, occluded sides (side_occlusion.h);
//    b. classification against the learned knowledge (classifier.h); a rectangle that
//       stands out of the wall behind it is no door (wall_protrusion.h);
//    c. for rectangles, corner refinement inside the region (landmark_corners.h), the
//       corners lifted onto the face's plane and completed from the class model where
//       unseen (landmark_lifting.h), and, for a class with a handle, the handle's evidence
//       (handle_evidence.h);
//    d. the accepted landmark's pose in the world (landmark_lifting.h).
// Every candidate not accepted is reported with the reason.
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera/stereo_camera.h"
#include "camera/stereo_frame.h"
#include "landmarks/detected_landmark.h"
#include "landmarks/landmark_extractor_options.h"
#include "landmarks/landmark_knowledge.h"

namespace comap::master::landmarks {

// A region that reached stereo but was not accepted (for evaluation and debugging).
struct RejectedCandidate {
  cv::Rect box;
  std::string reason;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
  double distance = 0.0;
};

struct StageTimings {  // milliseconds
  double preprocess = 0, dense_stereo = 0, regions = 0, classify = 0, corners = 0, total = 0;
  double extraction() const { return total - dense_stereo; }
};

struct LandmarkExtraction {
  std::vector<DetectedLandmark> landmarks;
  std::vector<RejectedCandidate> rejected;
  StageTimings timings;
  int regions = 0, level1_regions = 0, false_boundaries_removed = 0, candidates = 0;
  cv::Mat disparity;  // dense, CV_32F (empty when disabled)
  FloorFit floor;     // the floor fitted in it (ok: the pose used is corrected)
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();  // the pose used
  std::vector<cv::Rect> region_boxes;  // every region of the segmentation (diagnostics)
  cv::Mat region_labels;               // CV_32S at region scale (diagnostics)
};

class LandmarkExtractor {
 public:
  explicit LandmarkExtractor(LandmarkKnowledge knowledge, LandmarkExtractorOptions options = {});
  LandmarkExtraction extract(const camera::StereoFrame& input) const;

  const LandmarkKnowledge& knowledge() const { return knowledge_; }
  const LandmarkExtractorOptions& options() const { return options_; }

 private:
  LandmarkKnowledge knowledge_;
  LandmarkExtractorOptions options_;
};

}  // namespace comap::master::landmarks
