#include "eval_landmarks_command.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "landmark_evaluation.h"
#include "landmarks/landmark_knowledge_io.h"
#include "world.h"
#include "world_reader.h"

namespace comap::sim {

namespace {

cv::Rect box_of(const nlohmann::json& j) {
  return {j["box"][0].get<int>(), j["box"][1].get<int>(), j["box"][2].get<int>(),
          j["box"][3].get<int>()};
}

// Left image with boxes (truth missed: red with its reason; detected: green; rejected
// candidates: yellow) beside the segmentation in false colours.
void write_error_frame(const std::filesystem::path& dir, const RenderedStereo& frame,
                       const master::landmarks::LandmarkExtraction& result,
                       const nlohmann::json& errors) {
  cv::Mat left = frame.left.clone();
  for (const auto& r : result.rejected) cv::rectangle(left, r.box, cv::Scalar(0, 220, 255), 1);
  for (const auto& d : result.landmarks) cv::rectangle(left, d.box_left, cv::Scalar(0, 255, 0), 2);
  for (const auto& e : errors) {
    const bool missed = e.contains("lost_at");
    const cv::Rect b = box_of(e);
    const cv::Scalar colour = missed ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 0, 255);
    cv::rectangle(left, b, colour, 1);
    const std::string text = missed ? e["lost_at"].get<std::string>() : "false positive";
    cv::putText(left, text, cv::Point(std::max(0, b.x), std::max(12, b.y - 4)),
                cv::FONT_HERSHEY_PLAIN, 0.9, colour, 1);
  }
  cv::Mat segmentation(result.region_labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < segmentation.rows; ++y)
    for (int x = 0; x < segmentation.cols; ++x) {
      const int label = result.region_labels.at<int>(y, x);
      if (label < 0) continue;
      const unsigned h = static_cast<unsigned>(label) * 2654435761u;
      segmentation.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<std::uint8_t>(64 + (h & 191)),
                    static_cast<std::uint8_t>(64 + ((h >> 8) & 191)),
                    static_cast<std::uint8_t>(64 + ((h >> 16) & 191)));
    }
  cv::resize(segmentation, segmentation, left.size(), 0, 0, cv::INTER_NEAREST);
  cv::Mat both;
  cv::hconcat(left, segmentation, both);
  const int index = errors.at(0)["frame"].get<int>();
  bool false_positive = false;
  for (const auto& e : errors) false_positive |= !e.contains("lost_at");
  char name[64];
  std::snprintf(name, sizeof name, "frame_%04d_%s%s.png", index,
                frame.lighting == Lighting::day ? "day" : "night", false_positive ? "_fp" : "");
  cv::imwrite((dir / name).string(), both);
}

}  // namespace

int run_eval_landmarks(int frames, std::uint64_t seed, const std::string& world_path,
                       const std::string& knowledge_path, const std::string& dump_dir,
                       std::ostream& out) {
  // The targets are per core: OpenCV's own threads would blur the stage timings.
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  int status = 0;
  try {
    if (frames <= 0) throw std::invalid_argument("--frames must be > 0");
    const World world = load_world(world_path);
    EvaluationOptions options;
    options.frames = frames;
    options.seed = seed;
    if (!dump_dir.empty()) {
      std::filesystem::create_directories(dump_dir);
      options.on_error_frame =
          [&](const RenderedStereo& f, const master::landmarks::LandmarkExtraction& r,
              const nlohmann::json& errors) { write_error_frame(dump_dir, f, r, errors); };
    }
    nlohmann::json report;
    if (!knowledge_path.empty()) {
      const auto knowledge = master::landmarks::load_knowledge(knowledge_path);
      report = evaluate_landmarks(world, options, &knowledge);
      report["knowledge"] = knowledge_path;
    } else {
      report = evaluate_landmarks(world, options);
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

int run_eval_landmarks_generated(const GeneratedEvalFlags& f, std::ostream& out) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  int status = 0;
  try {
    if (f.frames <= 0) throw std::invalid_argument("--frames must be > 0");
    if (f.free_frames < 0) throw std::invalid_argument("--free-frames must be >= 0");
    WorldsEvaluationOptions o;
    o.score = parse_seed_range(f.score_seeds, "--world-seeds");
    if (!f.learn_seeds.empty()) o.learn = parse_seed_range(f.learn_seeds, "--learn-seeds");
    if (o.learn && !f.knowledge_path.empty())
      throw std::invalid_argument("give either --learn-seeds or --knowledge, not both");
    o.learn_frames = f.learn_frames;
    o.per_world.frames = f.frames;
    o.per_world.free_frames = f.free_frames;
    o.per_world.seed = f.seed;
    if (!f.pose_error.empty()) {
      const auto comma = f.pose_error.find(',');
      try {
        if (comma == std::string::npos) throw std::invalid_argument("");
        o.per_world.pose_error.pitch_deg = std::stod(f.pose_error.substr(0, comma));
        o.per_world.pose_error.height_m = std::stod(f.pose_error.substr(comma + 1));
      } catch (const std::exception&) {
        throw std::invalid_argument("--pose-error: '" + f.pose_error +
                                    "' is not DEG,M (pitch degrees, height metres)");
      }
    }
    // The extractor is told how uncertain the pose it is given is.
    o.per_world.extractor.classifier.pose_pitch_error_deg = o.per_world.pose_error.pitch_deg;
    o.per_world.extractor.classifier.pose_height_error = o.per_world.pose_error.height_m;
    o.per_world.extractor.floor_from_stereo = f.floor_fit;
    if (!f.dump_dir.empty())
      o.on_error_frame = [&f](std::uint64_t ws, const RenderedStereo& frame,
                              const master::landmarks::LandmarkExtraction& r,
                              const nlohmann::json& errors) {
        const std::filesystem::path dir =
            std::filesystem::path(f.dump_dir) / ("world-" + std::to_string(ws));
        std::filesystem::create_directories(dir);
        write_error_frame(dir, frame, r, errors);
      };
    nlohmann::json report;
    if (o.learn) {
      report = evaluate_on_generated_worlds(o);
    } else {
      if (f.knowledge_path.empty())
        throw std::invalid_argument("give --knowledge or --learn-seeds");
      const auto knowledge = master::landmarks::load_knowledge(f.knowledge_path);
      report = evaluate_on_generated_worlds(o, &knowledge);
      report["knowledge"] = f.knowledge_path;
    }
    report["seed"] = f.seed;
    report["floor_from_stereo"] = f.floor_fit;
    out << report.dump(2) << "\n";
  } catch (const std::exception& e) {
    out << nlohmann::json{{"error", e.what()}}.dump() << "\n";
    status = 1;
  }
  cv::setNumThreads(threads);
  return status;
}

}  // namespace comap::sim
