#pragma once
// `comap-sim eval-landmarks`: renders frames of the simulated stereo camera in a world
// (half by day, half by night), runs the landmark extractor on one core and prints the
// evaluation JSON (precision/recall per class, 3D centre and size errors, corner errors per
// detector, frames per second per stage).
#include <cstdint>
#include <ostream>
#include <string>

#include "landmark_evaluation.h"

namespace comap::sim {

// Knowledge: from `knowledge_path` (a `comap-sim learn` file) when not empty, else
// learned on sim frames whose seed is kept apart from the evaluation's. When `dump_dir` is
// not empty, every frame with a miss or a false positive is also written there as a PNG:
// the left image with the truth and detection boxes and the reason each miss was lost,
// beside the segmentation. Returns 0, or 1 after writing {"error": ...} to `out`.
int run_eval_landmarks(int frames, std::uint64_t seed, const std::string& world_path,
                       const std::string& knowledge_path, const std::string& dump_dir,
                       std::ostream& out);

// The flags of the run over generated worlds.
struct GeneratedEvalFlags {
  std::string score_seeds;  // "A-B": the worlds scored
  std::string learn_seeds;  // "C-D": learn on these (must not overlap); empty: knowledge_path
  std::string knowledge_path;
  int frames = 200;       // survey frames per world
  int free_frames = 20;   // landmark-free frames per world
  int learn_frames = 40;  // per learning world
  std::uint64_t seed = 1;
  std::string pose_error;  // "DEG,M": pitch and height error given to the extractor
  bool floor_fit = true;   // the extractor fits the floor in the dense disparity
  std::string dump_dir;    // not empty: error frames as PNGs in dump_dir/world-<seed>/
};
// `comap-sim eval-landmarks --world-seeds`: one JSON (evaluate_on_generated_worlds) to `out`.
// Returns 0, or 1 after writing {"error": ...} (overlapping ranges, bad flags).
int run_eval_landmarks_generated(const GeneratedEvalFlags& flags, std::ostream& out);

}  // namespace comap::sim
