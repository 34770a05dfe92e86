// The slave's per-scan texture projection and feature extraction on a simulated 120 x 400
// RoSi scan of the office (sim/worlds/office.yaml): the sensor in room C looking at the
// green door (door-c, 2.9 m away), a 640 x 480 camera 10 cm above the scanner.
//
// The camera image is rendered once by the sim camera renderer (daylight).
//
// Counters: `returns`, `seen` (texture), `regions` and `features` (extraction).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "camera_renderer.h"
#include "feature_extraction.h"
#include "feature_model.h"
#include "range_texture.h"
#include "rosi_simulator.h"
#include "world.h"
#include "world_reader.h"

namespace {

using namespace comap;

struct FeatureScene {
  std::unique_ptr<sim::World> world;
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_sensor_camera = Eigen::Isometry3d::Identity();
  camera::PinholeCamera camera;
  range::RangeImage image;     // untextured
  range::RangeImage textured;  // with the camera's colours
  cv::Mat camera_image;
  std::vector<slave::FeatureModel> models;
};

const FeatureScene& scene() {
  static const FeatureScene s = [] {
    FeatureScene s;
    const std::string root = COMAP_SOURCE_ROOT;
    s.world = std::make_unique<sim::World>(sim::load_world(root + "/sim/worlds/office.yaml"));
    s.models = slave::load_feature_models(root + "/slave/models/features.yaml");
    // Sensor at (4, 8.95, 0.6) looking -y (x = optical axis, z up).
    Eigen::Matrix3d R;
    R << 0, 1, 0, -1, 0, 0, 0, 0, 1;
    s.T_world_sensor.linear() = R;
    s.T_world_sensor.translation() = Eigen::Vector3d(4.0, 8.95, 0.6);
    s.T_sensor_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    s.T_sensor_camera.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);
    s.image =
        sim::simulate_scan(*s.world, range::RosiModel{}, s.T_world_sensor, sim::ScanNoise{}, 11);
    s.camera_image = sim::render_image(*s.world, camera::PinholeCamera{},
                                       s.T_world_sensor * s.T_sensor_camera, {}, 12);
    s.textured = s.image;
    slave::texture_range_image(s.textured, s.camera_image, s.camera, s.T_sensor_camera.inverse());
    return s;
  }();
  return s;
}

void BM_FeatureTextureProjection(benchmark::State& state) {
  const FeatureScene& s = scene();
  slave::RangeTexturer texturer(s.camera, s.T_sensor_camera.inverse());
  range::RangeImage image = s.image;
  slave::TextureStats stats;
  for (auto _ : state) {
    stats = texturer.texture(image, s.camera_image);
    benchmark::DoNotOptimize(image.colours_rgb.data());
  }
  state.counters["returns"] = stats.returns;
  state.counters["seen"] = stats.seen;
}
BENCHMARK(BM_FeatureTextureProjection)->Unit(benchmark::kMillisecond);

void BM_FeatureExtraction(benchmark::State& state) {
  const FeatureScene& s = scene();
  const slave::FeatureExtractor extractor(s.models);
  slave::FeatureExtraction result;
  for (auto _ : state) {
    result = extractor.extract(s.textured, s.T_world_sensor);
    benchmark::DoNotOptimize(result.features.data());
  }
  state.counters["regions"] = static_cast<double>(result.accepted.size() + result.rejected.size());
  state.counters["features"] = static_cast<double>(result.features.size());
}
BENCHMARK(BM_FeatureExtraction)->Unit(benchmark::kMillisecond);

}  // namespace
