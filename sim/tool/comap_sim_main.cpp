// comap-sim: record per-robot scan logs from a scenario, evaluate a map against the world's
// true surfaces, and describe a log.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "cloud/cloud_io.h"
#include "dds/bounded_string.h"
#include "dds/cdr_log.h"
#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "map_eval.h"
#include "rosi_simulator.h"
#include "scan_processor.h"
#include "scenario.h"
#include "simulated_slave.h"
#include "stereo_renderer.h"
#include "world_reader.h"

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
        const scan::ScanRecord record =
            sim::simulate_station_scan(scenario, world, robot, station, seq++,
                                       from_nanoseconds(kScenarioEpochNs), processor, with_camera);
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

// Landmarks a map found (comap-query landmarks JSON) against the world's doors and
// extinguishers: each truth matched to the nearest found landmark of its class in the gate.
int eval_landmarks(const std::string& landmarks_path, const sim::World& world, double gate) {
  std::ifstream in(landmarks_path);
  if (!in) throw std::runtime_error("cannot read '" + landmarks_path + "'");
  const nlohmann::json found = nlohmann::json::parse(in);
  if (!found.is_array()) throw std::runtime_error(landmarks_path + ": expected a JSON array");
  // A door is seen from either side of its wall: both leaf faces are true centres.
  struct Truth {
    std::string name, cls;
    std::vector<Eigen::Vector3d> centres;
  };
  std::vector<Truth> truths;
  const auto& spec = world.spec();
  for (const auto& d : spec.doors) {
    const Eigen::Vector3d front = d.face_centre(spec.floor.height);
    const Eigen::Vector3d back = front - Eigen::Vector3d(d.normal.x(), d.normal.y(), 0) *
                                             (d.wall_thickness + 2 * sim::Door::kLeafProud);
    truths.push_back({d.name, "door", {front, back}});
  }
  for (const auto& e : spec.extinguishers)
    truths.push_back({e.name, "fire_extinguisher", {e.base + Eigen::Vector3d(0, 0, e.height / 2)}});
  std::vector<bool> used(found.size(), false);
  nlohmann::json per_class = nlohmann::json::object();
  nlohmann::json matches = nlohmann::json::array();
  std::map<std::string, std::vector<double>> errors;
  for (const auto& t : truths) {
    auto& c = per_class[t.cls];
    if (c.is_null())
      c = {{"truth", 0}, {"found", 0}, {"false_positives", 0}, {"missed", nlohmann::json::array()}};
    c["truth"] = c.value("truth", 0) + 1;
    int best = -1;
    double best_d = gate;
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (used[i] || found[i].value("class", "") != t.cls) continue;
      const auto& p = found[i]["position"];
      double d = std::numeric_limits<double>::infinity();
      for (const auto& c : t.centres)
        d = std::min(d, (Eigen::Vector3d(p[0], p[1], p[2]) - c).norm());
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    if (best < 0) {
      c["missed"].push_back(t.name);
      continue;
    }
    used[best] = true;
    errors[t.cls].push_back(best_d);
    matches.push_back({{"truth", t.name},
                       {"class", t.cls},
                       {"landmark_id", found[best]["id"]},
                       {"centre_error", best_d},
                       {"observations", found[best]["observations"]}});
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    const std::string cls = found[i].value("class", "");
    auto& c = per_class[cls];
    if (c.is_null())
      c = {{"truth", 0}, {"found", 0}, {"false_positives", 0}, {"missed", nlohmann::json::array()}};
    c["found"] = c.value("found", 0) + 1;
    if (!used[i]) c["false_positives"] = c.value("false_positives", 0) + 1;
  }
  for (auto& [cls, e] : errors) {
    std::sort(e.begin(), e.end());
    per_class[cls]["matched"] = e.size();
    per_class[cls]["centre_error_median"] = e[e.size() / 2];
    per_class[cls]["centre_error_max"] = e.back();
  }
  std::cout << nlohmann::json{{"landmarks", landmarks_path},
                              {"gate", gate},
                              {"per_class", per_class},
                              {"matches", matches}}
                   .dump(2)
            << "\n";
  return 0;
}

nlohmann::json truth_json(const sim::LandmarkTruth& t) {
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& c : t.corners_world) corners.push_back({c.x(), c.y(), c.z()});
  return {{"class", t.landmark_class},
          {"element", t.element},
          {"centre", {t.centre_world.x(), t.centre_world.y(), t.centre_world.z()}},
          {"normal", {t.normal_world.x(), t.normal_world.y(), t.normal_world.z()}},
          {"corners", corners},
          {"size", {t.size.x(), t.size.y()}},
          {"visible_left", t.visible_left},
          {"visible_right", t.visible_right},
          {"distance", t.distance}};
}

void fill_image(comap_msg_Image& out, const cv::Mat& bgr, std::vector<std::uint8_t>& storage) {
  storage.assign(bgr.datastart, bgr.dataend);
  out.width = static_cast<std::uint16_t>(bgr.cols);
  out.height = static_cast<std::uint16_t>(bgr.rows);
  dds::copy_bounded(out.encoding, "bgr8");
  out.data._buffer = storage.data();
  out.data._length = out.data._maximum = static_cast<std::uint32_t>(storage.size());
  out.data._release = false;
}

// The master's stereo stream: frames from landmark survey poses, alternating day and night.
int record_stereo(const std::string& scenario_path, const std::string& out_path, int frames,
                  std::uint64_t seed) {
  const sim::Scenario scenario = sim::load_scenario(scenario_path);
  const sim::World world = sim::load_scenario_world(scenario);
  const sim::StereoRig rig;
  const auto poses = sim::landmark_survey_poses(world, frames, seed);
  const std::string tmp = out_path + ".partial";
  {
    dds::CdrLogWriter<comap_msg_StereoFrame> log(tmp);
    std::vector<std::uint8_t> left, right;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      sim::RenderOptions options;
      options.lighting = i % 2 ? sim::Lighting::night : sim::Lighting::day;
      const sim::StereoFrame frame = sim::render_stereo(world, rig, poses[i], options, seed + i);
      comap_msg_StereoFrame msg{};
      dds::copy_bounded(msg.robot_id, "master");
      msg.seq = static_cast<std::uint32_t>(i);
      msg.stamp = kScenarioEpochNs + static_cast<std::int64_t>(i) * 100'000'000;  // 10 Hz
      msg.T_world_left = dds::to_wire(frame.T_world_left);
      msg.fx = rig.camera.fx;
      msg.fy = rig.camera.fy;
      msg.cx = rig.camera.cx;
      msg.cy = rig.camera.cy;
      msg.baseline = rig.baseline;
      fill_image(msg.left, frame.left, left);
      fill_image(msg.right, frame.right, right);
      nlohmann::json truth = nlohmann::json::array();
      for (const auto& t : frame.truth) truth.push_back(truth_json(t));
      const std::string text = truth.dump();
      msg.truth_json = const_cast<char*>(text.c_str());
      log.write(msg, msg.stamp);
    }
    log.close();
  }
  fs::rename(tmp, out_path);
  std::cout << nlohmann::json{{"log", out_path},
                              {"frames", poses.size()},
                              {"bytes", fs::file_size(out_path)}}
                   .dump(2)
            << "\n";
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
  auto* evl = app.add_subcommand("eval-landmarks", "a landmark map against the world's landmarks");
  std::string landmarks_path;
  double gate = 0.5;
  evl->add_option("--landmarks", landmarks_path, "JSON from comap-query landmarks")
      ->required()
      ->check(CLI::ExistingFile);
  evl->add_option("--world", world_path, "world YAML")->check(CLI::ExistingFile);
  evl->add_option("--scenario", scenario, "scenario YAML (its world)")->check(CLI::ExistingFile);
  evl->add_option("--gate", gate, "metres: a truth matches a landmark this close")
      ->check(CLI::PositiveNumber);
  auto* rst = app.add_subcommand("record-stereo", "record the master's simulated stereo stream");
  std::string stereo_out = "stereo.mcap";
  int frames = 20;
  std::uint64_t seed = 1;
  rst->add_option("--scenario", scenario, "scenario YAML (its world)")
      ->required()
      ->check(CLI::ExistingFile);
  rst->add_option("--out", stereo_out, "output MCAP file");
  rst->add_option("--frames", frames, "stereo pairs (half day, half night)")
      ->check(CLI::PositiveNumber);
  rst->add_option("--seed", seed, "survey poses and sensor noise");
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
    if (evl->parsed()) {
      if (world_path.empty() && scenario.empty()) {
        std::fprintf(stderr, "comap-sim eval-landmarks: give --world or --scenario\n");
        return 2;
      }
      const sim::World world = world_path.empty()
                                   ? sim::load_scenario_world(sim::load_scenario(scenario))
                                   : sim::load_world(world_path);
      return eval_landmarks(landmarks_path, world, gate);
    }
    if (rst->parsed()) return record_stereo(scenario, stereo_out, frames, seed);
    if (inf->parsed()) return info(log_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comap-sim: %s\n", e.what());
    return 1;
  }
  return 2;
}
