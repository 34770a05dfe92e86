#pragma once
// Identification and classification of measured regions (candidate.h) against the learned
// knowledge (landmark_knowledge.h; learning in landmark_learning.h, the knowledge file in
// landmark_knowledge_io.h).
//
// `plausible_region` is the image-level test before any stereo: could the region be any
// class (colour, fill, size in pixels)? `classify` accepts a candidate for the class whose
// models it fits (colour, fill, stereo quality, for a rectangle enough of a straight
// upright outline seen, metric size, where it stands above the floor), the one of the best
// score among them, and only when at least `min_visibility` of it is seen in both images.
#include <string>

#include "landmarks/candidate.h"
#include "landmarks/landmark_knowledge.h"
#include "landmarks/region_growing.h"

namespace comap::master::landmarks {

struct ClassifierOptions {
  double max_view_angle = 1.40;  // 80 deg
  double max_plane_rms = 0.6;    // pixels
  double min_match_score = 0.6;
  double max_outline_off = 0.35;  // a rectangle's seen sides are straight
  double max_tilt = 0.35;         // radians between a rectangle's face and the vertical
  // The uncertainty of the camera pose the frame comes with: the height of an edge above the
  // floor is checked with a slack of pose_height_error + distance * tan(pose_pitch_error).
  double pose_height_error = 0.0;     // metres
  double pose_pitch_error_deg = 0.0;  // degrees
};

struct Classification {
  std::string landmark_class;  // empty: rejected
  double score = 0.0;
  double visibility_left = 0.0, visibility_right = 0.0;
  std::string reason;  // why rejected (or "ok")
};

// Image-level test before any stereo: could the region be any class (colour, fill, size)?
bool plausible_region(const Region& region, const LandmarkKnowledge& knowledge);

Classification classify(const Candidate& candidate, const LandmarkKnowledge& knowledge,
                        const ClassifierOptions& options = {});

}  // namespace comap::master::landmarks
