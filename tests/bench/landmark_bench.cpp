// Landmark extraction stages at 640x480 on one simulated stereo frame of the office world
// (a door in view), single-threaded OpenCV.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "landmark_evaluation.h"
#include "landmarks/landmark_corners.h"
#include "landmarks/landmark_extractor.h"
#include "landmarks/landmark_knowledge_io.h"
#include "random.h"
#include "simulated_stereo_camera.h"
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

}  // namespace
}  // namespace comap::master::landmarks
