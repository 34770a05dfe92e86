// Scan registration: comap's point-to-plane ICP (master/lib/registration) beside PCL's
// GeneralizedIterativeClosestPoint and IterativeClosestPoint (point-to-point), single
// threaded, on the same scan pairs and the same downsampled inputs:
//  - room: the seeded synthetic room of tests/master/registration/synthetic_scene.h (target
//    120,000 points, source 48,000, 1 cm noise, truth offset 15/-10/3 cm, 1/-1/4 deg), error
//    against the truth;
//  - 3dtk: scan001 onto scan000 of the 3DTK sample data from scan001's odometry, error
//    against slam6D's registration (a reference, not truth); skipped when absent.
// Inputs to PCL: the source voxel-downsampled like comap's (0.10 m), the target as comap's
// target points (0.05 m centroids with a plane). The targets are built once (comap: the
// RegistrationTarget, timed in BM_ComapTarget; PCL: the target's kd-tree and, for GICP, its
// covariances, cached by the reused object after the first iteration); per iteration each
// method aligns the source from the initial pose (PCL: including the source's kd-tree and
// GICP covariances, comap: including the downsampling). PCL settings: max correspondence
// distance 0.5 m (comap's schedule starts at 1.0 m and shrinks), 60 iterations,
// transformation epsilon 1e-8, GICP's 20-neighbour covariances.
// Counters: translation error (mm) and rotation error (deg) of the final pose, source points.
// BM_RegistrationVsPcl runs the three on the same pair in the same benchmark and reports
// each one's time and final error and the ratios: the CPU time of the benchmark's thread
// (one core; the machine may be shared, so wall time can include other processes' turns),
// comap's the median of 5 runs, PCL's of one run per benchmark iteration. The targets: comap
// under 30 ms per registration and at least 3x faster than GICP at equal or better error.
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "import_3dtk.h"
#include "master/registration/synthetic_scene.h"
#include "range/range_image.h"
#include "registration/point_to_plane_icp.h"
#include "registration/prepared_source.h"
#include "registration/registration_target.h"
#include "registration/voxel_hash.h"

namespace {

namespace reg = comap::master::registration;

struct ScanPair {
  std::vector<Eigen::Vector3f> source;         // raw, source frame
  std::vector<Eigen::Vector3f> target_points;  // raw, target frame
  reg::RegistrationTarget target;
  Eigen::Isometry3d T_initial, T_reference;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_source, pcl_target;
};

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3f>& points) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return cloud;
}

void finish(ScanPair& pair, std::vector<Eigen::Vector3f> target_points) {
  pair.target = reg::RegistrationTarget::build(target_points);
  pair.target_points = std::move(target_points);
  std::vector<Eigen::Vector3f> downsampled;
  reg::voxel_downsample(pair.source, reg::RegistrationOptions{}.source_voxel_size, downsampled);
  pair.pcl_source = to_pcl(downsampled);
  pair.pcl_target = to_pcl(pair.target.points());
}

const ScanPair& room_pair() {
  static const ScanPair pair = [] {
    namespace t = reg::testing;
    std::mt19937 rng(1234);
    const auto patches = t::room_patches();
    ScanPair p;
    const auto target_points = t::sample_patches(patches, 120000, 0.01, rng);
    p.T_reference = t::pose_from(0.15, -0.1, 0.03, 1, -1, 4);
    p.T_initial = Eigen::Isometry3d::Identity();
    p.source = t::to_source_frame(t::sample_patches(patches, 48000, 0.01, rng), p.T_reference);
    finish(p, target_points);
    return p;
  }();
  return pair;
}

std::vector<Eigen::Vector3f> robot_points(const comap::slave::Scan3dtk& scan,
                                          const Eigen::Isometry3d& T_world_robot) {
  std::vector<Eigen::Vector3f> points = comap::range::to_points(scan.image);
  const Eigen::Isometry3f T = (T_world_robot * scan.T_robot_sensor).cast<float>();
  for (auto& p : points) p = T * p;
  return points;
}

const std::optional<ScanPair>& real_pair() {
  static const std::optional<ScanPair> pair = []() -> std::optional<ScanPair> {
    const std::string dir = std::string(COMAP_SHARED_DATA) + "/3dtk";
    if (!std::filesystem::exists(dir + "/scan001.frames")) return std::nullopt;
    const auto scan0 = comap::slave::load_3dtk_scan(dir + "/scan000.3d");
    const auto scan1 = comap::slave::load_3dtk_scan(dir + "/scan001.3d");
    ScanPair p;
    p.T_initial = *scan1.T_world_robot_odometry;
    p.T_reference = *scan1.T_world_robot_registered();
    p.source = robot_points(scan1, Eigen::Isometry3d::Identity());
    finish(p, robot_points(
                  scan0, scan0.T_world_robot_registered().value_or(Eigen::Isometry3d::Identity())));
    return p;
  }();
  return pair;
}

const ScanPair* pair_for(benchmark::State& state, int which) {
  if (which == 0) return &room_pair();
  if (!real_pair()) {
    state.SkipWithError("3DTK sample data absent");
    return nullptr;
  }
  return &*real_pair();
}

void report(benchmark::State& state, const ScanPair& pair, const Eigen::Isometry3d& T) {
  state.counters["trans_err_mm"] = reg::testing::translation_error(T, pair.T_reference) * 1e3;
  state.counters["rot_err_deg"] = reg::testing::rotation_error_deg(T, pair.T_reference);
  state.counters["source_points"] = static_cast<double>(pair.pcl_source->size());
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// The target from the raw target points (what the mapper builds once per scan).
void BM_ComapTarget(benchmark::State& state) {
  const ScanPair* pair = pair_for(state, static_cast<int>(state.range(0)));
  if (!pair) return;
  for (auto _ : state) {
    auto target = reg::RegistrationTarget::build(pair->target_points);
    benchmark::DoNotOptimize(target);
  }
  state.counters["raw_points"] = static_cast<double>(pair->target_points.size());
  state.counters["target_points"] = static_cast<double>(pair->target.size());
}

void BM_ComapRegistration(benchmark::State& state) {
  const ScanPair* pair = pair_for(state, static_cast<int>(state.range(0)));
  if (!pair) return;
  reg::RegistrationResult result;
  for (auto _ : state) {
    result = reg::register_scan(pair->source, pair->target, pair->T_initial);
    benchmark::DoNotOptimize(result);
  }
  report(state, *pair, result.T_target_source);
  state.counters["icp_iterations"] = result.iterations;
  state.counters["converged"] = result.converged;
}

// The same from a source downsampled once (registration/prepared_source.h): what each
// further registration of the same scan costs.
void BM_ComapRegistrationPrepared(benchmark::State& state) {
  const ScanPair* pair = pair_for(state, static_cast<int>(state.range(0)));
  if (!pair) return;
  const reg::RegistrationOptions options;
  const auto prepared = reg::PreparedSource::prepare(pair->source, options.source_voxel_size);
  reg::RegistrationResult result;
  for (auto _ : state) {
    result = reg::register_scan(prepared, pair->target, pair->T_initial, options);
    benchmark::DoNotOptimize(result);
  }
  report(state, *pair, result.T_target_source);
  state.counters["icp_iterations"] = result.iterations;
}

template <typename Registration>
void configure_pcl(Registration& registration, const ScanPair& pair) {
  registration.setInputTarget(pair.pcl_target);
  registration.setMaxCorrespondenceDistance(0.5);
  registration.setMaximumIterations(60);
  registration.setTransformationEpsilon(1e-8);
}

template <typename Registration>
void run_pcl(benchmark::State& state, Registration& registration, const ScanPair& pair) {
  configure_pcl(registration, pair);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  const Eigen::Matrix4f guess = pair.T_initial.matrix().cast<float>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (auto _ : state) {
    registration.setInputSource(pair.pcl_source);
    registration.align(aligned, guess);
    benchmark::DoNotOptimize(aligned);
  }
  T.matrix() = registration.getFinalTransformation().template cast<double>();
  report(state, pair, T);
  state.counters["converged"] = registration.hasConverged();
}

void BM_PclGicp(benchmark::State& state) {
  const ScanPair* pair = pair_for(state, static_cast<int>(state.range(0)));
  if (!pair) return;
  pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
  run_pcl(state, gicp, *pair);
}

void BM_PclIcp(benchmark::State& state) {
  const ScanPair* pair = pair_for(state, static_cast<int>(state.range(0)));
  if (!pair) return;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  run_pcl(state, icp, *pair);
}

// One PCL registration from the initial pose: its final pose and thread CPU time.
template <typename Registration>
Eigen::Isometry3d time_pcl(Registration& registration, const ScanPair& pair, double* ms) {
  pcl::PointCloud<pcl::PointXYZ> aligned;
  const double start = thread_cpu_ms();
  registration.setInputSource(pair.pcl_source);
  registration.align(aligned, pair.T_initial.matrix().cast<float>());
  *ms = thread_cpu_ms() - start;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = registration.getFinalTransformation().template cast<double>();
  return T;
}

// comap, PCL GICP and PCL ICP on the same pair in one benchmark: time (ms, thread CPU) and
// final error (mm, deg) of each, and GICP's and ICP's time over comap's (the speed-up).
void BM_RegistrationVsPcl(benchmark::State& state) {
  const ScanPair* pair = pair_for(state, static_cast<int>(state.range(0)));
  if (!pair) return;
  pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  configure_pcl(gicp, *pair);
  configure_pcl(icp, *pair);
  std::vector<double> comap_ms, gicp_ms, icp_ms;
  Eigen::Isometry3d T_comap, T_gicp, T_icp;
  for (auto _ : state) {
    for (int k = 0; k < 5; ++k) {
      const double start = thread_cpu_ms();
      const auto result = reg::register_scan(pair->source, pair->target, pair->T_initial);
      comap_ms.push_back(thread_cpu_ms() - start);
      T_comap = result.T_target_source;
    }
    double ms = 0;
    T_gicp = time_pcl(gicp, *pair, &ms);
    gicp_ms.push_back(ms);
    T_icp = time_pcl(icp, *pair, &ms);
    icp_ms.push_back(ms);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double comap = median(comap_ms), gicp_time = median(gicp_ms), icp_time = median(icp_ms);
  auto error = [&](const char* name, const Eigen::Isometry3d& T) {
    state.counters[std::string(name) + "_trans_err_mm"] =
        reg::testing::translation_error(T, pair->T_reference) * 1e3;
    state.counters[std::string(name) + "_rot_err_deg"] =
        reg::testing::rotation_error_deg(T, pair->T_reference);
  };
  state.counters["comap_ms"] = comap;
  state.counters["gicp_ms"] = gicp_time;
  state.counters["icp_ms"] = icp_time;
  error("comap", T_comap);
  error("gicp", T_gicp);
  error("icp", T_icp);
  state.counters["gicp_over_comap"] = gicp_time / comap;
  state.counters["icp_over_comap"] = icp_time / comap;
  const bool no_worse = reg::testing::translation_error(T_comap, pair->T_reference) <=
                            reg::testing::translation_error(T_gicp, pair->T_reference) &&
                        reg::testing::rotation_error_deg(T_comap, pair->T_reference) <=
                            reg::testing::rotation_error_deg(T_gicp, pair->T_reference);
  state.counters["meets_30ms"] = comap < 30.0;
  state.counters["meets_3x_gicp_at_no_worse_error"] = gicp_time >= 3.0 * comap && no_worse;
  state.counters["source_raw_points"] = static_cast<double>(pair->source.size());
  state.counters["source_points"] = static_cast<double>(pair->pcl_source->size());
}

// Argument: 0 = room, 1 = 3dtk.
BENCHMARK(BM_ComapTarget)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComapRegistration)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComapRegistrationPrepared)
    ->ArgName("pair")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegistrationVsPcl)
    ->ArgName("pair")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclGicp)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclIcp)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
