// comap-sim: record per-robot scan logs from a scenario, evaluate a map against the world's
// true surfaces, and describe a log.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cloud/cloud_io.h"
#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "map_eval.h"
#include "rosi_simulator.h"
#include "scan_processor.h"
#include "scenario.h"
#include "simulated_camera.h"

namespace {

using namespace comap;
namespace fs = std::filesystem;

// Logs carry stamps from a fixed epoch so a re-recorded log is byte-identical.
constexpr std::int64_t kScenarioEpochNs = 1'767'225'600'000'000'000;  // 2026-01-01T00:00:00Z

int record(const std::string& scenario_path, const std::string& out_dir,
           const std::vector<std::string>& only, const std::string& models_path, bool with_camera) {
  const sim::Scenario scenario = sim::load_scenario(scenario_path);
  const sim::World world = sim::load_scenario_world(scenario);
  // Each scan is processed as the slave would: camera texture, features, mesh recipe.
  slave::ScanProcessor processor(slave::load_feature_models(models_path),
                                 slave::SlaveCamera::above_scanner());
  fs::create_directories(out_dir);
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& robot : scenario.robots) {
    if (!only.empty() && std::find(only.begin(), only.end(), robot.id) == only.end()) continue;
    const std::string path = (fs::path(out_dir) / (robot.id + ".mcap")).string();
    const std::string tmp = path + ".partial";
    std::size_t features = 0;
    {
      dds::ScanLogWriter log(tmp);
      std::uint32_t seq = 0;
      for (const sim::Station& station : sim::robot_stations(scenario, robot)) {
        scan::ScanRecord record;
        record.robot_id = robot.id;
        record.seq = seq++;
        record.stamp = from_nanoseconds(kScenarioEpochNs) + station.stamp_offset;
        record.T_world_robot = station.T_world_robot_estimate;
        record.T_robot_sensor = robot.T_robot_sensor;
        const Eigen::Isometry3d T_world_sensor = station.T_world_robot * robot.T_robot_sensor;
        record.image = sim::simulate_scan(world, scenario.rosi, T_world_sensor, scenario.scan_noise,
                                          station.scan_seed);
        const cv::Mat image = with_camera
                                  ? slave::simulate_camera_image(world, processor.camera(),
                                                                 T_world_sensor, station.scan_seed)
                                  : cv::Mat();
        processor.process(record, with_camera ? &image : nullptr);
        features += record.features.size();
        log.write(record);
      }
      log.close();
    }
    fs::rename(tmp, path);  // a crash never leaves a half-written log under the real name
    summary.push_back({{"robot", robot.id},
                       {"log", path},
                       {"scans", dds::count_scans(path)},
                       {"features", features},
                       {"bytes", fs::file_size(path)}});
  }
  std::cout << summary.dump(2) << "\n";
  return 0;
}

int eval(const std::string& map_path, const std::string& world_path,
         const std::string& scenario_path) {
  const auto points = pcl_bridge::read_cloud(map_path);
  std::vector<Eigen::Isometry3d> stations;
  range::RosiModel model;
  sim::World world = [&] {
    if (scenario_path.empty()) return sim::load_world(world_path);
    const auto scenario = sim::load_scenario(scenario_path);
    model = scenario.rosi;
    for (const auto& robot : scenario.robots)
      for (const auto& station : sim::robot_stations(scenario, robot))
        stations.push_back(station.T_world_robot * robot.T_robot_sensor);
    return world_path.empty() ? sim::load_scenario_world(scenario) : sim::load_world(world_path);
  }();
  const sim::MapQuality q = sim::evaluate_map(points, world, stations, model);
  nlohmann::json out = {{"map", map_path},
                        {"map_points", q.num_map_points},
                        {"rms", q.rms},
                        {"p95", q.p95},
                        {"max", q.max},
                        {"surface_samples", q.num_samples},
                        {"completeness_world", q.completeness_world}};
  if (!stations.empty()) {
    out["visible_samples"] = q.num_visible;
    out["completeness"] = q.completeness_visible;
  } else {
    out["completeness"] = q.completeness_world;
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

int info(const std::string& log_path) {
  dds::ScanLogReader reader(log_path);
  nlohmann::json scans = nlohmann::json::array();
  while (auto sample = reader.next()) {
    scans.push_back({{"robot", sample->robot_id},
                     {"seq", sample->seq},
                     {"stamp_ns", sample->stamp},
                     {"rows", sample->image.rows},
                     {"cols", sample->image.cols}});
  }
  std::cout << nlohmann::json{{"log", log_path}, {"scans", scans.size()}, {"entries", scans}}.dump(
                   2)
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"comap-sim: simulated RoSi logs and map evaluation"};
  app.require_subcommand(1);
  std::string scenario, out_dir = "sim/logs", map_path, world_path, log_path;
  std::vector<std::string> robots;
  auto* rec = app.add_subcommand("record", "record one MCAP scan log per robot of a scenario");
  rec->add_option("--scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  rec->add_option("--out", out_dir, "output folder (one ROBOT.mcap each)");
  rec->add_option("--robot", robots, "record only these robots");
  std::string models = COMAP_SOURCE_ROOT "/slave/models/features.yaml";
  bool no_camera = false;
  rec->add_option("--feature-models", models, "the slave's feature models (YAML)")
      ->check(CLI::ExistingFile);
  rec->add_flag("--no-camera", no_camera, "no slave camera: no texture, no features");
  auto* ev =
      app.add_subcommand("eval", "RMS distance to the true surfaces and completeness of a map");
  ev->add_option("--map", map_path, "map file (.ply or .pcd)")
      ->required()
      ->check(CLI::ExistingFile);
  ev->add_option("--world", world_path, "world YAML")->check(CLI::ExistingFile);
  ev->add_option("--scenario", scenario,
                 "scenario YAML: completeness counts only what its stations could see")
      ->check(CLI::ExistingFile);
  auto* inf = app.add_subcommand("info", "list the scans in a log");
  inf->add_option("--log", log_path, "MCAP scan log")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    if (rec->parsed()) return record(scenario, out_dir, robots, models, !no_camera);
    if (ev->parsed()) {
      if (world_path.empty() && scenario.empty()) {
        std::fprintf(stderr, "comap-sim eval: give --world or --scenario\n");
        return 2;
      }
      return eval(map_path, world_path, scenario);
    }
    if (inf->parsed()) return info(log_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comap-sim: %s\n", e.what());
    return 1;
  }
  return 2;
}
