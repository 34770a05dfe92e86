#pragma once
// Evaluation of the landmark extractor on the simulated stereo camera: renders frames of a
// world (half by day, half by night) from the survey poses, runs the extractor, matches
// detections to the ground truth and reports precision/recall per class, 3D centre and
// size errors, corner errors per corner detector and the speed of every stage, as JSON.
// Also the learning phase on sim frames (disjoint from the evaluation's by seed), and the
// evaluation over generated worlds (world_generator.h): learning on one range of world seeds,
// scoring on another that never overlaps it, with landmark-free frames for false positives
// and a perturbed camera pose given to the extractor.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "landmarks/landmark_extractor.h"
#include "landmarks/landmark_learning.h"
#include "stereo_renderer.h"
#include "world.h"

namespace comap::sim {

namespace landmarks = master::landmarks;

// Labelled examples from one frame: every landmark seen whole in both images (visibility
// >= min_visibility) whose region the segmentation finds; door handles where `world` puts
// them (the default lever position without it).
std::vector<landmarks::LabelledExample> examples_from_frame(
    const RenderedStereo& frame, const landmarks::LandmarkExtractorOptions& options,
    double min_visibility = 0.9, const World* world = nullptr);

struct SimLearningOptions {
  int frames = 160;
  std::uint64_t seed = 0x1ea2;  // poses and noise; keep it apart from evaluation seeds
  landmarks::LearningOptions learning;
  landmarks::LandmarkExtractorOptions extractor;
};

// The learning phase on sim frames (half day, half night): the `comap-sim learn` core.
landmarks::LandmarkKnowledge learn_from_sim(const World& world, const SimLearningOptions& options,
                                            int* examples_used = nullptr);

// The error put on the camera pose the extractor is given (the renderer uses the true one):
// per frame, a pitch of +-pitch_deg about the camera's x axis and +-height_m along the
// world's z, signs drawn per frame from the seed.
struct PoseError {
  double pitch_deg = 0.0;
  double height_m = 0.0;
};

struct EvaluationOptions {
  int frames = 40;
  int free_frames = 0;  // landmark-free frames (landmark_free_poses), scored for false positives
  std::uint64_t seed = 1;
  double min_visibility = 0.75;  // truths seen less than this are not required
  double match_iou = 0.4;        // detection box vs truth box
  landmarks::LandmarkExtractorOptions extractor;
  SimLearningOptions learning;  // used when no knowledge is given
  PoseError pose_error;
  bool details = true;  // per-detection lists (false positives, misses, hits) in the report
  // Called for every frame with a missed truth or a false positive, with those errors (the
  // report's miss and false-positive entries of that frame). For debugging; may be empty.
  std::function<void(const RenderedStereo&, const landmarks::LandmarkExtraction&,
                     const nlohmann::json&)>
      on_error_frame;
};

// Knowledge: learned on sim frames with learning.seed unless given.
nlohmann::json evaluate_landmarks(const World& world, const EvaluationOptions& options,
                                  const landmarks::LandmarkKnowledge* knowledge = nullptr);

// An inclusive range of world seeds, "A-B" or "A" on the command line.
struct SeedRange {
  std::uint64_t first = 0, last = 0;
  std::size_t size() const { return static_cast<std::size_t>(last - first + 1); }
  bool overlaps(const SeedRange& o) const { return first <= o.last && o.first <= last; }
  std::string text() const;
};
// Throws std::invalid_argument naming `what` for anything but "A" or "A-B" with A <= B.
SeedRange parse_seed_range(const std::string& text, const std::string& what);

// Labelled examples from generated worlds `seeds` (`frames` survey frames each, day and
// night), the handles where each door's is; and the knowledge they teach.
landmarks::LandmarkKnowledge learn_from_generated_worlds(const SeedRange& seeds, int frames,
                                                         const SimLearningOptions& options,
                                                         int* examples_used = nullptr);

struct WorldsEvaluationOptions {
  SeedRange score{1000, 1019};
  // Learning worlds; none: the knowledge is given. Must not overlap `score`.
  std::optional<SeedRange> learn;
  int learn_frames = 40;        // per learning world
  EvaluationOptions per_world;  // frames, free_frames, pose error, matching; details off
  // Called for every frame of world `world_seed` with a missed truth or a false positive (as
  // EvaluationOptions::on_error_frame). For debugging on tuning worlds; may be empty.
  std::function<void(std::uint64_t world_seed, const RenderedStereo&,
                     const landmarks::LandmarkExtraction&, const nlohmann::json&)>
      on_error_frame;
};

// Scores every world of `score` (knowledge given, or learned on `learn`): one JSON with the
// pooled figures per class, the figures per layout family and per world, and the worst world
// (lowest mean recall over the classes it has truths of). Throws std::invalid_argument for
// overlapping ranges or neither knowledge nor learning range.
nlohmann::json evaluate_on_generated_worlds(const WorldsEvaluationOptions& options,
                                            const landmarks::LandmarkKnowledge* given = nullptr);

}  // namespace comap::sim
