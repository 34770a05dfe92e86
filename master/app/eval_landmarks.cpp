#include "eval_landmarks.h"

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <stdexcept>

#include "landmarks/classifier.h"
#include "landmarks/evaluation.h"
#include "world.h"

namespace comap::master {

int run_eval_landmarks(int frames, std::uint64_t seed, const std::string& world_path,
                       std::ostream& out) {
  return run_eval_landmarks(frames, seed, world_path, "", out);
}

int run_eval_landmarks(int frames, std::uint64_t seed, const std::string& world_path,
                       const std::string& knowledge_path, std::ostream& out) {
  // The targets are per core: OpenCV's own threads would blur the stage timings.
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  int status = 0;
  try {
    if (frames <= 0) throw std::invalid_argument("--frames must be > 0");
    const sim::World world = sim::load_world(world_path);
    landmarks::EvaluationOptions options;
    options.frames = frames;
    options.seed = seed;
    nlohmann::json report;
    if (!knowledge_path.empty()) {
      const auto knowledge = landmarks::load_knowledge(knowledge_path);
      report = landmarks::evaluate_landmarks(world, options, &knowledge);
      report["knowledge"] = knowledge_path;
    } else {
      report = landmarks::evaluate_landmarks(world, options);
    }
    report["world"] = world_path;
    out << report.dump(2) << "\n";
  } catch (const std::exception& e) {
    out << nlohmann::json{{"error", e.what()}}.dump() << "\n";
    status = 1;
  }
  cv::setNumThreads(threads);
  return status;
}

}  // namespace comap::master
