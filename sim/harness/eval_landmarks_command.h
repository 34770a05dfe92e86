#pragma once
// `comap-sim eval-landmarks`: renders frames of the simulated stereo camera in a world
// (half by day, half by night), runs the landmark extractor on one core and prints the
// evaluation JSON (precision/recall per class, 3D centre and size errors, corner errors per
// detector, frames per second per stage).
#include <cstdint>
#include <ostream>
#include <string>

namespace comap::sim {

// Knowledge: from `knowledge_path` (a `comap-sim learn` file) when not empty, else
// learned on sim frames whose seed is kept apart from the evaluation's. When `dump_dir` is
// not empty, every frame with a miss or a false positive is also written there as a PNG:
// the left image with the truth and detection boxes and the reason each miss was lost,
// beside the segmentation. Returns 0, or 1 after writing {"error": ...} to `out`.
int run_eval_landmarks(int frames, std::uint64_t seed, const std::string& world_path,
                       const std::string& knowledge_path, const std::string& dump_dir,
                       std::ostream& out);

}  // namespace comap::sim
