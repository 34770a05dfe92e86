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
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "import_3dtk.h"
#include "master/registration/synthetic_scene.h"
#include "range/range_image.h"
#include "registration/point_to_plane_icp.h"
#include "registration/registration_target.h"
#include "registration/voxel_hash.h"

namespace {

namespace reg = comap::master::registration;

struct ScanPair {
  std::vector<Eigen::Vector3f> source;  // raw, source frame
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

void finish(ScanPair& pair, const std::vector<Eigen::Vector3f>& target_points) {
  pair.target = reg::RegistrationTarget::build(target_points);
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

void BM_ComapTarget(benchmark::State& state) {
  const ScanPair* pair = pair_for(state, static_cast<int>(state.range(0)));
  if (!pair) return;
  for (auto _ : state) {
    auto target = reg::RegistrationTarget::build(
        pair->pcl_target->empty() ? std::vector<Eigen::Vector3f>{} : pair->target.points());
    benchmark::DoNotOptimize(target);
  }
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
  state.counters["iterations"] = result.iterations;
  state.counters["converged"] = result.converged;
}

template <typename Registration>
void run_pcl(benchmark::State& state, Registration& registration, const ScanPair& pair) {
  registration.setInputTarget(pair.pcl_target);
  registration.setMaxCorrespondenceDistance(0.5);
  registration.setMaximumIterations(60);
  registration.setTransformationEpsilon(1e-8);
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

// Argument: 0 = room, 1 = 3dtk.
BENCHMARK(BM_ComapTarget)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComapRegistration)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclGicp)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclIcp)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
