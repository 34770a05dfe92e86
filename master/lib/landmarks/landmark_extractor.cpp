#include "landmarks/landmark_extractor.h"

#include <algorithm>
#include <chrono>
#include <opencv2/imgproc.hpp>

#include "landmarks/candidate_measurement.h"
#include "landmarks/classifier.h"
#include "landmarks/dense_stereo.h"
#include "landmarks/depth_agreement.h"
#include "landmarks/floor_from_stereo.h"
#include "landmarks/handle_evidence.h"
#include "landmarks/landmark_corners.h"
#include "landmarks/landmark_lifting.h"
#include "landmarks/preprocess.h"
#include "landmarks/region_growing.h"
#include "landmarks/wall_protrusion.h"

namespace comap::master::landmarks {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

void record_segmentation(const Segmentation& seg, LandmarkExtraction& out) {
  out.regions = static_cast<int>(seg.regions.size());
  out.level1_regions = seg.level1_regions;
  out.false_boundaries_removed = seg.false_boundaries_removed;
  out.region_boxes.reserve(seg.regions.size());
  for (const Region& r : seg.regions) out.region_boxes.push_back(r.box);
  out.region_labels = seg.labels;
}

// The class model a candidate is accepted for, or null with the reason in `cls`.
const ClassModel* accepted_model(const Candidate& c, const FrameView& frame,
                                 const LandmarkKnowledge& knowledge,
                                 const LandmarkExtractorOptions& options, Classification& cls) {
  cls = classify(c, knowledge, options.classifier);
  const ClassModel* model =
      cls.landmark_class.empty() ? nullptr : knowledge.find(cls.landmark_class);
  if (model && !frame.disparity.empty() &&
      disagrees_with_dense_depth(frame.disparity, c.box,
                                 model->shape == Shape::rectangle ? c.face_plane() : c.stereo.plane,
                                 options.depth_agreement_px, options.depth_agreement_relative)) {
    cls.landmark_class.clear();
    cls.reason = "depth disagrees";
    model = nullptr;
  }
  if (model && model->shape == Shape::rectangle && !frame.disparity.empty() &&
      protrudes_from_wall(frame.disparity, c.box, c.face_plane(), frame.camera,
                          options.max_door_protrusion)) {
    cls.landmark_class.clear();
    cls.reason = "protrudes from the wall";
    model = nullptr;
  }
  if (model && model->shape == Shape::cylinder && !frame.disparity.empty() &&
      flush_with_wall(frame.disparity, c.box, c.stereo.plane, frame.camera,
                      options.min_cylinder_standoff, options.standoff_resolution_px)) {
    cls.landmark_class.clear();
    cls.reason = "flush with the wall";
    model = nullptr;
  }
  return model;
}

// The landmark of an accepted region, as seen in the left image (its pose comes later).
DetectedLandmark seen_landmark(const Region& r, const Segmentation& seg, const Candidate& c,
                               const Classification& cls, Shape shape, const cv::Rect& image) {
  DetectedLandmark lm;
  lm.landmark_class = cls.landmark_class;
  lm.score = cls.score;
  lm.region = r.label;
  lm.box_left = r.box;
  lm.visibility_left = cls.visibility_left;
  lm.visibility_right = cls.visibility_right;
  lm.disparity = shape == Shape::rectangle ? c.face_plane() : c.stereo.plane;
  lm.surroundings_used = shape == Shape::rectangle && c.stereo.surround_ok;
  lm.colour_rgb = {cv::saturate_cast<std::uint8_t>(r.mean_bgr[2]),
                   cv::saturate_cast<std::uint8_t>(r.mean_bgr[1]),
                   cv::saturate_cast<std::uint8_t>(r.mean_bgr[0])};
  lm.mask_roi = cv::Rect(r.box.x - 6, r.box.y - 6, r.box.width + 12, r.box.height + 12) & image;
  lm.mask = region_mask(seg, r.label, lm.mask_roi);
  lm.corners_px = c.quad_px;
  lm.clipped = {c.clipped_left, c.clipped_right, c.clipped_top, c.clipped_bottom};
  lm.occluded = {c.occluded_left, c.occluded_right, c.occluded_top, c.occluded_bottom};
  return lm;
}

// The per-region steps of one frame.
struct RegionSteps {
  const camera::StereoFrame& in;
  const FrameView& frame;
  const Segmentation& seg;
  const RegionStereoOptions& stereo;
  const LandmarkKnowledge& knowledge;
  const LandmarkExtractorOptions& options;
  LandmarkExtraction& out;
  double corner_ms = 0.0;

  // A rectangle's refined corners on its face, completed where unseen; the reason when the
  // handle's evidence rejects it, else null.
  const char* lift_rectangle(const Candidate& c, const ClassModel& model, DetectedLandmark& lm,
                             Corners3d& corners, Eigen::Vector3d& normal) {
    const auto tc = Clock::now();
    lm.corners_px =
        landmark_corners(frame.pre.grey, lm, options.corner_method, options, &lm.corner_detected);
    corner_ms += ms_since(tc);
    corners = corners_on_plane(frame.camera, lm.corners_px, c.face_plane());
    complete_from_model(frame.T_world_left, model, c.bottom_unseen(), c.top_unseen(), corners,
                        lm.corner_extrapolated);
    if (model.handle) {
      // Sides (left, right, top, bottom) cut by the border or hidden.
      std::array<bool, 4> unseen{};
      for (int side = 0; side < 4; ++side) unseen[side] = lm.clipped[side] || lm.occluded[side];
      const HandleEvidence h = handle_evidence(in.left, lm.corners_px, corners, frame.camera, model,
                                               frame.pre.gain, {unseen[0], unseen[1]});
      if (const char* why = handle_rejection(h, unseen)) return why;
    }
    normal = corners_normal(corners, normal);
    return nullptr;
  }

  void examine(const Region& r) {
    const Candidate c = measure_candidate(r, seg, frame, stereo, options);
    RejectedCandidate rej{r.box, "", Eigen::Vector2d::Zero(), 0.0};
    if (!c.stereo.ok) {
      rej.reason = "stereo";
      out.rejected.push_back(rej);
      return;
    }
    rej.size = c.planar.size;
    rej.distance = c.planar.centre_camera.norm();
    Classification cls;
    const ClassModel* model = accepted_model(c, frame, knowledge, options, cls);
    if (!model) {
      rej.reason = cls.reason;
      out.rejected.push_back(rej);
      return;
    }
    const cv::Rect image(0, 0, in.left.cols, in.left.rows);
    DetectedLandmark lm = seen_landmark(r, seg, c, cls, model->shape, image);
    const Measurement& g = c.measurement(model->shape);
    Corners3d corners = g.corners_camera;
    Eigen::Vector3d normal = g.normal_camera;
    if (model->shape == Shape::rectangle) {
      if (const char* why = lift_rectangle(c, *model, lm, corners, normal)) {
        rej.reason = cls.landmark_class + ": " + why;
        out.rejected.push_back(rej);
        return;
      }
    }
    place_landmark(corners, normal, frame.T_world_left, lm);
    out.landmarks.push_back(std::move(lm));
  }
};

}  // namespace

LandmarkExtractor::LandmarkExtractor(LandmarkKnowledge knowledge, LandmarkExtractorOptions options)
    : knowledge_(std::move(knowledge)), options_(std::move(options)) {}

LandmarkExtraction LandmarkExtractor::extract(const camera::StereoFrame& in) const {
  LandmarkExtraction out;
  const auto t_start = Clock::now();

  auto t = Clock::now();
  const Preprocessed pre = preprocess(in.left, options_.preprocess);
  cv::Mat right_grey;
  cv::cvtColor(in.right, right_grey, cv::COLOR_BGR2GRAY);
  out.timings.preprocess = ms_since(t);

  if (options_.dense_stereo) {
    t = Clock::now();
    out.disparity = compute_disparity(pre.grey, right_grey, options_.dense);
    out.timings.dense_stereo = ms_since(t);
  }

  out.T_world_left = in.T_world_left;
  LandmarkExtractorOptions options = options_;
  if (options_.floor_from_stereo && !out.disparity.empty()) {
    out.floor = fit_floor(out.disparity, in.camera, in.T_world_left, 0.0, options_.floor);
    if (out.floor.ok) {
      out.T_world_left = pose_on_floor(in.T_world_left, out.floor, 0.0);
      ClassifierOptions& c = options.classifier;
      c.pose_pitch_error_deg = std::min(c.pose_pitch_error_deg, options_.fitted_pitch_error_deg);
      c.pose_height_error = std::min(c.pose_height_error, options_.fitted_height_error);
    }
  }

  t = Clock::now();
  const Segmentation seg = grow_regions(pre, options_.regions);
  out.timings.regions = ms_since(t);
  record_segmentation(seg, out);

  t = Clock::now();
  const FrameView frame{pre, right_grey, out.disparity, in.camera, out.T_world_left};
  const RegionStereoOptions stereo = region_stereo_options(options_.stereo, pre.gain);
  RegionSteps steps{in, frame, seg, stereo, knowledge_, options, out};
  for (const Region& r : seg.regions) {
    if (!plausible_region(r, knowledge_)) continue;
    ++out.candidates;
    steps.examine(r);
  }
  out.timings.corners = steps.corner_ms;
  out.timings.classify = ms_since(t) - steps.corner_ms;
  out.timings.total = ms_since(t_start);
  return out;
}

}  // namespace comap::master::landmarks
