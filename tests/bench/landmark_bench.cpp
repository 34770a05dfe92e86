// Landmark extraction stages at 640x480 on one simulated stereo frame of the office world
// (a door in view), single-threaded OpenCV; and the whole extractor as eval-landmarks runs it
// (the shipped knowledge, the floor fitted from stereo) over frames of generated worlds.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "landmark_evaluation.h"
#include "landmarks/landmark_corners.h"
#include "landmarks/landmark_extractor.h"
#include "landmarks/landmark_knowledge_io.h"
#include "random.h"
#include "simulated_stereo_camera.h"
#include "world_generator.h"
#include "world_reader.h"

namespace comap::master::landmarks {
namespace {

struct Fixture {
  sim::StereoRig rig;
  camera::StereoFrame input;
  LandmarkKnowledge knowledge;
  Preprocessed pre;
  Segmentation seg;
  cv::Mat right_grey;
  std::vector<DetectedLandmark> landmarks;

  Fixture() {
    cv::setNumThreads(1);
    const sim::World world = sim::load_world(COMAP_SOURCE_ROOT "/sim/worlds/office.yaml");
    knowledge = load_knowledge(COMAP_SOURCE_ROOT "/master/models/landmarks.yaml");
    const auto poses = sim::landmark_survey_poses(world, 1, 42);
    input = sim::stereo_frame_of(sim::render_stereo(world, rig, poses.at(0), {}, 42), rig);
    pre = preprocess(input.left);
    seg = grow_regions(pre);
    cv::cvtColor(input.right, right_grey, cv::COLOR_BGR2GRAY);
    landmarks = LandmarkExtractor(knowledge).extract(input).landmarks;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_LandmarkPreprocess(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(preprocess(f.input.left));
}
BENCHMARK(BM_LandmarkPreprocess)->Unit(benchmark::kMillisecond);

void BM_LandmarkDenseStereo(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(compute_disparity(f.pre.grey, f.right_grey));
}
BENCHMARK(BM_LandmarkDenseStereo)->Unit(benchmark::kMillisecond);

void BM_LandmarkRegionGrowing(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(grow_regions(f.pre));
}
BENCHMARK(BM_LandmarkRegionGrowing)->Unit(benchmark::kMillisecond);

void BM_LandmarkRegionStereo(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<int> regions;
  for (const Region& r : f.seg.regions)
    if (plausible_region(r, f.knowledge)) regions.push_back(r.label);
  for (auto _ : state)
    for (int i : regions) {
      const Region& r = f.seg.regions[static_cast<std::size_t>(i)];
      benchmark::DoNotOptimize(
          match_region(f.pre.grey, f.pre.dx, f.right_grey, r.box, region_mask(f.seg, i, r.box)));
    }
  state.counters["regions"] = static_cast<double>(regions.size());
}
BENCHMARK(BM_LandmarkRegionStereo)->Unit(benchmark::kMillisecond);

void BM_LandmarkCorners(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto method = static_cast<CornerMethod>(state.range(0));
  if (f.landmarks.empty()) {
    state.SkipWithError("no landmark in the fixture frame");
    return;
  }
  const LandmarkExtractorOptions options;
  for (auto _ : state)
    for (const auto& lm : f.landmarks)
      benchmark::DoNotOptimize(landmark_corners(f.pre.grey, lm, method, options, nullptr));
  state.SetLabel(to_string(method));
}
BENCHMARK(BM_LandmarkCorners)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_LandmarkExtractorNoDense(benchmark::State& state) {
  const Fixture& f = fixture();
  LandmarkExtractorOptions o;
  o.dense_stereo = false;
  const LandmarkExtractor ex(f.knowledge, o);
  for (auto _ : state) benchmark::DoNotOptimize(ex.extract(f.input));
}
BENCHMARK(BM_LandmarkExtractorNoDense)->Unit(benchmark::kMillisecond);

void BM_LandmarkExtractorWhole(benchmark::State& state) {
  const Fixture& f = fixture();
  const LandmarkExtractor ex(f.knowledge);
  for (auto _ : state) benchmark::DoNotOptimize(ex.extract(f.input));
}
BENCHMARK(BM_LandmarkExtractorWhole)->Unit(benchmark::kMillisecond);

// 16 frames of the generated worlds 100-103 (tuning worlds, day and night, 3 survey frames and
// one landmark-free frame each), rendered once.
struct GeneratedFrames {
  LandmarkKnowledge knowledge;
  std::vector<camera::StereoFrame> frames;

  GeneratedFrames() {
    cv::setNumThreads(1);
    knowledge = load_knowledge(COMAP_SOURCE_ROOT "/master/models/landmarks.yaml");
    const sim::StereoRig rig;
    for (std::uint64_t ws = 100; ws <= 103; ++ws) {
      const sim::World world(sim::generate_world(ws));
      auto poses = sim::landmark_survey_poses(world, 3, ws);
      for (const auto& p : sim::landmark_free_poses(world, 1, ws)) poses.push_back(p);
      for (std::size_t i = 0; i < poses.size(); ++i) {
        sim::RenderOptions ro;
        ro.lighting = i % 2 == 0 ? sim::Lighting::day : sim::Lighting::night;
        frames.push_back(
            sim::stereo_frame_of(sim::render_stereo(world, rig, poses[i], ro, ws * 16 + i), rig));
      }
    }
  }
};

const GeneratedFrames& generated_frames() {
  static const GeneratedFrames f;
  return f;
}

// Milliseconds per frame of the whole extractor (`pipeline`: with dense stereo and the floor
// fit) and of its extraction (the same less dense stereo, StageTimings::extraction), over the
// generated frames in turn; the counters are per frame.
void BM_LandmarkExtractorGenerated(benchmark::State& state) {
  const GeneratedFrames& g = generated_frames();
  LandmarkExtractorOptions o;
  o.floor_from_stereo = true;
  const LandmarkExtractor ex(g.knowledge, o);
  double extraction_ms = 0.0, dense_ms = 0.0, classify_ms = 0.0, candidates = 0.0;
  std::size_t i = 0, n = 0;
  for (auto _ : state) {
    const LandmarkExtraction r = ex.extract(g.frames[i]);
    i = (i + 1) % g.frames.size();
    ++n;
    extraction_ms += r.timings.extraction();
    dense_ms += r.timings.dense_stereo;
    classify_ms += r.timings.classify + r.timings.corners;
    candidates += r.candidates;
  }
  const double per = n > 0 ? 1.0 / static_cast<double>(n) : 0.0;
  state.counters["extraction_ms"] = extraction_ms * per;
  state.counters["extraction_fps"] = extraction_ms > 0 ? 1000.0 / (extraction_ms * per) : 0.0;
  state.counters["dense_stereo_ms"] = dense_ms * per;
  state.counters["classify_ms"] = classify_ms * per;
  state.counters["candidates"] = candidates * per;
  state.counters["frames"] = static_cast<double>(g.frames.size());
}
BENCHMARK(BM_LandmarkExtractorGenerated)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
}  // namespace comap::master::landmarks
