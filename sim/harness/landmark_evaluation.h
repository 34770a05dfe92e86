#pragma once
// Evaluation of the landmark extractor on the simulated stereo camera: renders frames of a
// world (half by day, half by night) from the survey poses, runs the extractor, matches
// detections to the ground truth and reports precision/recall per class, 3D centre and
// size errors, corner errors per corner detector and the speed of every stage, as JSON.
// Also the learning phase on sim frames (disjoint from the evaluation's by seed).
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "landmarks/landmark_extractor.h"
#include "landmarks/landmark_learning.h"
#include "stereo_renderer.h"
#include "world.h"

namespace comap::sim {

namespace landmarks = master::landmarks;

// Labelled examples from one frame: every landmark seen whole in both images (visibility
// >= min_visibility) whose region the segmentation finds.
std::vector<landmarks::LabelledExample> examples_from_frame(
    const RenderedStereo& frame, const landmarks::LandmarkExtractorOptions& options,
    double min_visibility = 0.9);

struct SimLearningOptions {
  int frames = 160;
  std::uint64_t seed = 0x1ea2;  // poses and noise; keep it apart from evaluation seeds
  landmarks::LearningOptions learning;
  landmarks::LandmarkExtractorOptions extractor;
};

// The learning phase on sim frames (half day, half night): the `comap-sim learn` core.
landmarks::LandmarkKnowledge learn_from_sim(const World& world, const SimLearningOptions& options,
                                            int* examples_used = nullptr);

struct EvaluationOptions {
  int frames = 40;
  std::uint64_t seed = 1;
  double min_visibility = 0.75;  // truths seen less than this are not required
  double match_iou = 0.4;        // detection box vs truth box
  landmarks::LandmarkExtractorOptions extractor;
  SimLearningOptions learning;  // used when no knowledge is given
  // Called for every frame with a missed truth or a false positive, with those errors (the
  // report's miss and false-positive entries of that frame). For debugging; may be empty.
  std::function<void(const RenderedStereo&, const landmarks::LandmarkExtraction&,
                     const nlohmann::json&)>
      on_error_frame;
};

// Knowledge: learned on sim frames with learning.seed unless given.
nlohmann::json evaluate_landmarks(const World& world, const EvaluationOptions& options,
                                  const landmarks::LandmarkKnowledge* knowledge = nullptr);

}  // namespace comap::sim
