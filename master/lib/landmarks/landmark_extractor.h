#pragma once
// The master's stereo landmark extractor: pre-processing, (optional) dense stereo,
// multi-level region growing, per-region stereo correspondence and 3D measurement,
// classification against the learned knowledge, and corners inside each accepted region,
// lifted to 3D. A pure function of its input; timings per stage come with the result.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "landmarks/classifier.h"
#include "landmarks/dense_stereo.h"
#include "landmarks/landmark_map.h"
#include "landmarks/preprocess.h"
#include "landmarks/region_growing.h"
#include "landmarks/region_stereo.h"
#include "landmarks/sojka_corners.h"

namespace comap::master::landmarks {

struct StereoInput {
  cv::Mat left, right;  // CV_8UC3 BGR, rectified
  camera::StereoCamera camera;
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
  std::int64_t stamp_ns = 0;
};

struct LandmarkExtractorOptions {
  PreprocessOptions preprocess;
  RegionGrowingOptions regions;
  RegionStereoOptions stereo;
  bool dense_stereo = true;  // SGBM disparity for the whole frame (context and occlusion)
  DenseStereoOptions dense;
  ClassifierOptions classifier;
  CornerMethod corner_method = CornerMethod::sojka;
  CornerOptions corners;
  double corner_gate_px = 5.0;         // a detected corner replaces the region's corner within
  double corner_gate_fraction = 0.08;  // max(gate_px, fraction * smaller box side)
  // A door that stands against the surroundings by more than this (metres) in the dense
  // disparity is a cabinet or other free-standing box, not a door set in a wall.
  double max_door_protrusion = 0.2;
  // A surface nearer than the region's plane by this much (metres) beside a side occludes it.
  double occluder_margin = 0.3;
  // Dense stereo's disparity noise (pixels): an occluder must be nearer by more than it, and
  // a surface below a face that is within it of the floor (within floor_tolerance of z = 0,
  // metres) is taken for the floor.
  double dense_disparity_noise = 1.0;
  double floor_tolerance = 0.1;
};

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

  LandmarkObservation observation(std::int64_t stamp_ns = 0) const;
};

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
  cv::Mat disparity;                   // dense, CV_32F (empty when disabled)
  std::vector<cv::Rect> region_boxes;  // every region of the segmentation (diagnostics)
  cv::Mat region_labels;               // CV_32S at region scale (diagnostics)
};

class LandmarkExtractor {
 public:
  explicit LandmarkExtractor(LandmarkKnowledge knowledge, LandmarkExtractorOptions options = {});
  LandmarkExtraction extract(const StereoInput& input) const;

  const LandmarkKnowledge& knowledge() const { return knowledge_; }
  const LandmarkExtractorOptions& options() const { return options_; }

 private:
  LandmarkKnowledge knowledge_;
  LandmarkExtractorOptions options_;
};

// The four corners of a detected landmark as `method` finds them inside its region:
// each of the region's corners is replaced by the nearest detected corner within the gate.
// `detected` says which were found. Pixels of the left image.
std::array<cv::Point2f, 4> landmark_corners(const cv::Mat& left_grey, const DetectedLandmark& lm,
                                            CornerMethod method,
                                            const LandmarkExtractorOptions& options,
                                            std::array<bool, 4>* detected);

// The quadrilateral (TL, TR, BR, BL) of a region mask: lines fitted to its four sides.
// `off_line` (left, right, top, bottom) receives each side's share of outline points more
// than 3.5 px off its line: a straight side has almost none.
std::array<cv::Point2f, 4> mask_quad(const cv::Mat& mask, const cv::Point& origin,
                                     std::array<double, 4>* off_line = nullptr);

}  // namespace comap::master::landmarks
