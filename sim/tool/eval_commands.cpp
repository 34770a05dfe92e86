// comap-sim eval | eval-landmark-map | eval-landmarks | learn: what the robots made, against
// the simulated world's truth (each says which truth it used).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cloud/cloud_io.h"
#include "commands.h"
#include "eval_landmarks_command.h"
#include "landmark_evaluation.h"
#include "landmark_map_eval.h"
#include "landmarks/landmark_knowledge_io.h"
#include "map_eval.h"
#include "process/data_files.h"
#include "scenario.h"
#include "world_reader.h"

namespace comap::sim {

namespace {

struct WorldFlags {
  std::string world, scenario;
  // The world named by --world, else the scenario's.
  World load() const {
    if (world.empty() && scenario.empty())
      throw std::invalid_argument("give --world or --scenario");
    return world.empty() ? load_scenario_world(load_scenario(scenario)) : load_world(world);
  }
};

void add_world_flags(CLI::App* app, WorldFlags& f, const char* scenario_help) {
  app->add_option("--world", f.world, "world YAML")->check(CLI::ExistingFile);
  app->add_option("--scenario", f.scenario, scenario_help)->check(CLI::ExistingFile);
}

// Truth: the world's surfaces; with a scenario, completeness counts only what its stations
// could see.
int eval_map(const std::string& map_path, const WorldFlags& f) {
  const auto points = pcl_bridge::read_cloud(map_path);
  std::vector<Eigen::Isometry3d> stations;
  range::RosiModel model;
  if (!f.scenario.empty()) {
    const auto scenario = load_scenario(f.scenario);
    model = scenario.rosi;
    for (const auto& robot : scenario.robots)
      for (const auto& station : robot_stations(scenario, robot))
        stations.push_back(station.T_world_robot * robot.T_robot_sensor);
  }
  const MapQuality q = evaluate_map(points, f.load(), stations, model);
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

// Truth: the world's doors and extinguishers.
int eval_landmark_map(const std::string& landmarks_path, const WorldFlags& f, double gate) {
  std::ifstream in(landmarks_path);
  if (!in) throw std::runtime_error("cannot read '" + landmarks_path + "'");
  nlohmann::json report = score_landmark_map(nlohmann::json::parse(in), f.load(), gate);
  report["landmarks"] = landmarks_path;
  std::cout << report.dump(2) << "\n";
  return 0;
}

struct LearnFlags {
  std::string scenario = process::data_file("sim/scenarios/office.yaml"), out = "knowledge.yaml";
  int frames = 48;
};

// Truth: the labels of the rendered frames (the learning phase's examples).
int learn(const LearnFlags& f) {
  const World world = load_scenario_world(load_scenario(f.scenario));
  SimLearningOptions options;
  options.frames = f.frames;
  int used = 0;
  const auto knowledge = learn_from_sim(world, options, &used);
  master::landmarks::save_knowledge(knowledge, f.out);
  std::cout << nlohmann::json{{"out", f.out},
                              {"frames", f.frames},
                              {"examples", used},
                              {"classes", knowledge.classes.size()}}
                   .dump()
            << "\n";
  return 0;
}

struct ExtractorFlags {
  int frames = 40;
  std::uint64_t seed = 1;
  std::string scenario = process::data_file("sim/scenarios/office.yaml");
  std::string knowledge = process::data_file("master/models/landmarks.yaml");
  std::string dump_dir;
};

}  // namespace

std::vector<Command> add_eval_commands(CLI::App& app) {
  auto map_path = std::make_shared<std::string>();
  auto mf = std::make_shared<WorldFlags>();
  auto* ev = app.add_subcommand("eval", "a fused map's RMS to the true surfaces, completeness");
  ev->add_option("--map", *map_path, "map file (.ply or .pcd)")
      ->required()
      ->check(CLI::ExistingFile);
  add_world_flags(ev, *mf, "scenario YAML: completeness counts only what its stations could see");

  auto landmarks_path = std::make_shared<std::string>();
  auto lf = std::make_shared<WorldFlags>();
  auto gate = std::make_shared<double>(0.5);
  auto* elm = app.add_subcommand("eval-landmark-map",
                                 "a landmark map (comap-query landmarks) against the world's");
  elm->add_option("--landmarks", *landmarks_path, "JSON from comap-query landmarks")
      ->required()
      ->check(CLI::ExistingFile);
  add_world_flags(elm, *lf, "scenario YAML (its world)");
  elm->add_option("--gate", *gate, "metres: a truth matches a landmark this close")
      ->check(CLI::PositiveNumber);

  auto xf = std::make_shared<ExtractorFlags>();
  auto* evl = app.add_subcommand(
      "eval-landmarks", "the master's landmark extractor on rendered frames: precision, recall");
  evl->add_option("--frames", xf->frames, "frames (half day, half night)")
      ->check(CLI::PositiveNumber);
  evl->add_option("--seed", xf->seed, "poses and noise");
  evl->add_option("--scenario", xf->scenario, "scenario whose world is rendered")
      ->check(CLI::ExistingFile);
  evl->add_option("--knowledge", xf->knowledge,
                  "landmark knowledge (default: the shipped one; learned when absent)");
  evl->add_option("--dump-errors", xf->dump_dir,
                  "folder: write every frame with a miss or a false positive as a PNG");

  auto nf = std::make_shared<LearnFlags>();
  auto* lrn = app.add_subcommand("learn", "learn the landmark models from labelled sim frames");
  lrn->add_option("--scenario", nf->scenario, "scenario whose world is rendered")
      ->check(CLI::ExistingFile);
  lrn->add_option("--frames", nf->frames, "labelled frames")->check(CLI::PositiveNumber);
  lrn->add_option("--out", nf->out, "knowledge file to write (YAML)");

  return {
      {ev, [map_path, mf] { return eval_map(*map_path, *mf); }},
      {elm, [landmarks_path, lf, gate] { return eval_landmark_map(*landmarks_path, *lf, *gate); }},
      {evl,
       [xf] {
         return run_eval_landmarks(
             xf->frames, xf->seed, load_scenario(xf->scenario).world_path,
             std::filesystem::exists(xf->knowledge) ? xf->knowledge : std::string(), xf->dump_dir,
             std::cout);
       }},
      {lrn, [nf] { return learn(*nf); }}};
}

}  // namespace comap::sim
