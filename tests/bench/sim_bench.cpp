// The simulator's own costs on the shipped office: one 640x480 camera image (day and night
// light), one stereo pair and one RoSi scan (48,000 beams). They set how fast logs are recorded and
// how fast a live simulated fleet can run; the targets on one idle core are < 60 ms per image and <
// 15 ms per scan.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "camera_renderer.h"
#include "rosi_simulator.h"
#include "scenario.h"
#include "simulated_stereo_camera.h"
#include "stereo_renderer.h"
#include "world_reader.h"

namespace comap::sim {
namespace {

// A camera at `eye` looking along horizontal `forward` (image x = right, y = down).
Eigen::Isometry3d looking(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward) {
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

// Down the corridor, into a room, at a door; state.range(0): 0 day, 1 night.
void BM_RenderOfficeImage(benchmark::State& state) {
  static const World world = load_world(COMAP_SOURCE_ROOT "/sim/worlds/office.yaml");
  const camera::PinholeCamera cam;
  const Eigen::Isometry3d views[] = {
      looking({0.8, 5.0, 1.2}, {1, 0, 0}), looking({19.0, 4.6, 1.2}, {-1, 0.15, 0}),
      looking({11.0, 1.0, 1.2}, {1, 0.4, 0}), looking({3.0, 8.5, 1.2}, {0.5, -1, 0})};
  RenderOptions options;
  options.lighting = state.range(0) ? Lighting::night : Lighting::day;
  std::uint64_t n = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(render_image(world, cam, views[n % 4], options, n));
    ++n;
  }
}
BENCHMARK(BM_RenderOfficeImage)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One stereo pair with its landmark truth, at the master's survey poses (day and night in
// turn), as comap-sim stereo-camera renders them; the target on one idle core is < 150 ms.
void BM_RenderOfficeStereo(benchmark::State& state) {
  static const World world = load_world(COMAP_SOURCE_ROOT "/sim/worlds/office.yaml");
  const StereoRig rig;
  const auto poses = landmark_survey_poses(world, 8, 21);
  std::size_t i = 0;
  for (auto _ : state) {
    RenderOptions options;
    options.lighting = i % 2 ? Lighting::night : Lighting::day;
    benchmark::DoNotOptimize(render_stereo(world, rig, poses[i % poses.size()], options, i));
    ++i;
  }
}
BENCHMARK(BM_RenderOfficeStereo)->Unit(benchmark::kMillisecond);

// Every station of the shipped scenario in turn.
void BM_SimulateOfficeScan(benchmark::State& state) {
  static const Scenario scenario = load_scenario(COMAP_SOURCE_ROOT "/sim/scenarios/office.yaml");
  static const World world = load_scenario_world(scenario);
  std::vector<Eigen::Isometry3d> sensors;
  std::vector<std::uint64_t> seeds;
  for (const RobotSpec& robot : scenario.robots)
    for (const Station& st : robot_stations(scenario, robot)) {
      sensors.push_back(st.T_world_robot * robot.T_robot_sensor);
      seeds.push_back(st.scan_seed);
    }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % sensors.size();
    benchmark::DoNotOptimize(
        simulate_scan(world, scenario.rosi, sensors[k], scenario.scan_noise, seeds[k]));
  }
}
BENCHMARK(BM_SimulateOfficeScan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace comap::sim
