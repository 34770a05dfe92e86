// comap-sim eval | map-logs | eval-landmark-map | eval-landmarks | learn: what the robots made,
// against the simulated world's truth (each says which truth it used).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "cloud/cloud_io.h"
#include "commands.h"
#include "dds/cli_checks.h"
#include "dds/scan_convert.h"
#include "eval_landmarks_command.h"
#include "landmark_evaluation.h"
#include "landmark_map_eval.h"
#include "landmarks/landmark_knowledge_io.h"
#include "map/voxel_map.h"
#include "map_eval.h"
#include "offline_mapping.h"
#include "pose_error.h"
#include "process/data_files.h"
#include "scan_store.h"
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

nlohmann::json figures(const ErrorFigures& f, double scale) {
  const auto round = [scale](double v) { return std::round(v * scale * 100.0) / 100.0; };
  return {{"median", round(f.median)}, {"p95", round(f.p95)}, {"max", round(f.max)}};
}

// Truth of a stored scan: the true pose of the scenario station with the scan's stamp (the
// scenario epoch + the station's offset: recorded logs, whatever robot id replays them), else
// the station `seq` of the robot `robot_id` (a live simulated slave stamps with its clock).
class StationTruth {
 public:
  explicit StationTruth(const Scenario& scenario) {
    for (const auto& robot : scenario.robots)
      for (const auto& station : robot_stations(scenario, robot)) {
        by_stamp_[kScenarioEpochNs + station.stamp_offset.count()] = station.T_world_robot;
        by_seq_[{robot.id, static_cast<std::uint32_t>(station.index)}] = station.T_world_robot;
      }
  }
  const Eigen::Isometry3d* find(const scan::ScanRecord& scan) const {
    if (auto it = by_stamp_.find(to_nanoseconds(scan.stamp)); it != by_stamp_.end())
      return &it->second;
    if (auto it = by_seq_.find({scan.robot_id, scan.seq}); it != by_seq_.end()) return &it->second;
    return nullptr;
  }

 private:
  std::map<std::int64_t, Eigen::Isometry3d> by_stamp_;
  std::map<std::pair<std::string, std::uint32_t>, Eigen::Isometry3d> by_seq_;
};

// The absolute pose error of the poses the master holds for its stored scans (its pose
// graph's optimized pose where the store has one, else the pose the slave sent) against the
// scenario's true station poses.
nlohmann::json eval_trajectory(const std::string& store_path, const Scenario& scenario) {
  const StationTruth truth(scenario);
  master::ScanStore store(store_path);
  const master::ScanStore::PoseMap optimized = store.pose_map();
  std::vector<PosePair> pairs, as_sent;
  std::map<std::string, std::vector<PosePair>> per_robot;
  nlohmann::json unmatched = nlohmann::json::array();
  std::size_t scans = 0, scored_optimized = 0;
  store.for_each([&](const master::StoredScan& stored) {
    ++scans;
    const scan::ScanRecord scan = dds::scan_from_cdr(stored.payload);
    const Eigen::Isometry3d* T = truth.find(scan);
    if (!T) {
      unmatched.push_back(scan.robot_id + "/" + std::to_string(scan.seq));
      return;
    }
    Eigen::Isometry3d held = scan.T_world_robot;
    if (auto it = optimized.find({stored.robot_id, stored.seq}); it != optimized.end()) {
      held = it->second;
      ++scored_optimized;
    }
    pairs.push_back({held, *T});
    as_sent.push_back({scan.T_world_robot, *T});
    per_robot[scan.robot_id].push_back(pairs.back());
  });
  const auto report = [](const std::vector<PosePair>& p) {
    const PoseErrors e = absolute_pose_error(p);
    return nlohmann::json{{"scans", e.poses},
                          {"translation_mm", figures(e.translation, 1e3)},
                          {"rotation_deg", figures(e.rotation, 180.0 / M_PI)}};
  };
  nlohmann::json out = report(pairs);
  out["truth used"] = "the true station poses of " + scenario.source +
                      ", matched by scan stamp (scenario epoch + station offset), else by "
                      "robot id and seq";
  out["poses scored"] = "T_world_robot of every scan in the master's store " + store_path +
                        ": the optimized pose for " + std::to_string(scored_optimized) +
                        ", the pose the slave sent for " +
                        std::to_string(pairs.size() - scored_optimized);
  out["scored_optimized"] = scored_optimized;
  // The slaves' own estimates, for comparison (the same as above without optimized poses).
  out["as_sent"] = report(as_sent);
  out["stored_scans"] = scans;
  out["unmatched"] = unmatched;
  nlohmann::json robots = nlohmann::json::object();
  for (const auto& [id, p] : per_robot) robots[id] = report(p);
  out["per_robot"] = robots;
  return out;
}

std::string one_decimal(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

// Truth: the world's surfaces; with a scenario, completeness counts only what its stations
// could see, and with a store, the scans' poses are scored against the stations' true poses.
nlohmann::json evaluate_map_file(const std::string& map_path, const WorldFlags& f,
                                 const std::string& store_path) {
  const auto points = pcl_bridge::read_cloud(map_path);
  std::vector<Eigen::Isometry3d> stations;
  range::RosiModel model;
  std::optional<Scenario> scenario;
  if (!f.scenario.empty()) {
    scenario = load_scenario(f.scenario);
    model = scenario->rosi;
    for (const auto& robot : scenario->robots)
      for (const auto& station : robot_stations(*scenario, robot))
        stations.push_back(station.T_world_robot * robot.T_robot_sensor);
  }
  const MapQuality q = evaluate_map(points, f.load(), stations, model);
  const double completeness = stations.empty() ? q.completeness_world : q.completeness_visible;
  nlohmann::json out = {{"map", map_path},
                        {"map_points", q.num_map_points},
                        {"rms", q.rms},
                        {"p95", q.p95},
                        {"max", q.max},
                        {"surface_samples", q.num_samples},
                        {"completeness_world", q.completeness_world},
                        {"completeness", completeness},
                        {"wall_thickness_p95", q.wall_thickness_p95},
                        {"offset_valid", q.offset_valid},
                        {"offset", {q.offset.x(), q.offset.y(), q.offset.z()}}};
  out["truth used"] =
      "the true surfaces of " + (f.world.empty() ? scenario->world_path : f.world) +
      (stations.empty() ? std::string()
                        : "; visibility from the true station poses of " + scenario->source);
  if (!stations.empty()) out["visible_samples"] = q.num_visible;
  std::string line = "map RMS " + one_decimal(q.rms * 1e3) + " mm, p95 " +
                     one_decimal(q.p95 * 1e3) + " mm, wall thickness p95 " +
                     one_decimal(q.wall_thickness_p95 * 1e3) + " mm, completeness " +
                     one_decimal(completeness * 100.0) + " %";
  if (q.offset_valid) line += ", offset " + one_decimal(q.offset.norm() * 1e3) + " mm";
  if (!store_path.empty()) {
    if (!scenario) throw std::invalid_argument("--store needs --scenario (the true poses)");
    out["trajectory"] = eval_trajectory(store_path, *scenario);
    const auto& t = out["trajectory"];
    const auto figures_of = [](const nlohmann::json& e) {
      return one_decimal(e["translation_mm"]["median"]) + "/" +
             one_decimal(e["translation_mm"]["p95"]) + "/" +
             one_decimal(e["translation_mm"]["max"]) + " mm, " +
             one_decimal(e["rotation_deg"]["median"]) + "/" +
             one_decimal(e["rotation_deg"]["p95"]) + "/" + one_decimal(e["rotation_deg"]["max"]) +
             " deg";
    };
    // The master's poses, and beside them the poses the slaves sent (their odometry).
    line += "; pose error median/p95/max " + figures_of(t) +
            " (as sent: " + figures_of(t["as_sent"]) + ")";
  }
  out["summary"] = line;
  return out;
}

int eval_map(const std::string& map_path, const WorldFlags& f, const std::string& store_path) {
  std::cout << evaluate_map_file(map_path, f, store_path).dump(2) << "\n";
  return 0;
}

struct MapLogsFlags {
  WorldFlags world;
  std::vector<std::string> logs;
  std::string out;
  double voxel_size = 0.0, range_noise = 0.005;
  bool no_registration = false;
  // Overrides of the master's mapping options (ScanMapperOptions), for experiments.
  master::ScanMapperOptions mapper;
};

// The master's mapping of recorded logs without DDS (sim/harness/offline_mapping.h), then the
// evaluation of eval --store: the map and the stored poses against the scenario's truth. The
// mapping reads only the logs; the truth enters in the evaluation alone.
int map_logs_command(const MapLogsFlags& f) {
  if (f.world.scenario.empty()) throw std::invalid_argument("map-logs needs --scenario");
  std::optional<master::ScanMapperOptions> mapping;
  if (!f.no_registration) mapping = f.mapper;
  const double voxel_size =
      f.voxel_size > 0 ? f.voxel_size : map::VoxelMap::voxel_size_for(f.range_noise);
  const std::string store_path = f.out + ".db", map_path = f.out + ".ply";
  const OfflineMappingResult mapped = map_logs(f.logs, store_path, voxel_size, mapping);
  pcl_bridge::write_cloud(map_path, mapped.map_points);
  nlohmann::json out = evaluate_map_file(map_path, f.world, store_path);
  // Per scan and per registration against the truth: where the error comes from.
  const Scenario scenario = load_scenario(f.world.scenario);
  std::map<std::pair<std::string, std::uint32_t>, Eigen::Isometry3d> sensor_truth;
  for (const auto& robot : scenario.robots)
    for (const auto& station : robot_stations(scenario, robot))
      sensor_truth[{robot.id, static_cast<std::uint32_t>(station.index)}] =
          station.T_world_robot * robot.T_robot_sensor;
  nlohmann::json links = nlohmann::json::array();
  std::vector<double> link_t, link_r;
  for (const auto& l : mapped.links) {
    const auto a = sensor_truth.find({l.robot_a, l.seq_a});
    const auto b = sensor_truth.find({l.robot_b, l.seq_b});
    if (a == sensor_truth.end() || b == sensor_truth.end()) continue;
    const Eigen::Isometry3d e = (a->second.inverse() * b->second).inverse() * l.T_a_b;
    const double et = e.translation().norm() * 1e3,
                 er = Eigen::AngleAxisd(e.rotation()).angle() * 180.0 / M_PI;
    if (l.active) {
      link_t.push_back(et);
      link_r.push_back(er);
    }
    links.push_back(l.robot_a + "#" + std::to_string(l.seq_a) + " <- " + l.robot_b + "#" +
                    std::to_string(l.seq_b) + (l.active ? "" : " (refused)") + ": " +
                    one_decimal(et) + " mm " + one_decimal(er * 100) + " cdeg");
  }
  const ErrorFigures lt = error_figures(link_t), lr = error_figures(link_r);
  out["registration_error"] = {
      {"truth used", "the true relative sensor poses of the scenario's stations"},
      {"active", link_t.size()},
      {"translation_mm", {{"median", lt.median}, {"p95", lt.p95}, {"max", lt.max}}},
      {"rotation_deg", {{"median", lr.median}, {"p95", lr.p95}, {"max", lr.max}}},
      {"links", links}};
  nlohmann::json per_scan = nlohmann::json::array();
  {
    master::ScanStore store(store_path);
    for (const auto& [key, T_world_robot] : store.pose_map()) {
      for (const auto& robot : scenario.robots) {
        if (robot.id != key.first) continue;
        const auto t = sensor_truth.find(key);
        if (t == sensor_truth.end()) continue;
        const Eigen::Isometry3d truth_robot = t->second * robot.T_robot_sensor.inverse();
        const Eigen::Isometry3d e = truth_robot.inverse() * T_world_robot;
        const Eigen::Vector3d d = T_world_robot.translation() - truth_robot.translation();
        per_scan.push_back(
            key.first + "#" + std::to_string(key.second) + ": " + one_decimal(d.norm() * 1e3) +
            " mm (world x " + one_decimal(d.x() * 1e3) + ", y " + one_decimal(d.y() * 1e3) + ") " +
            one_decimal(Eigen::AngleAxisd(e.rotation()).angle() * 18000.0 / M_PI) + " cdeg");
      }
    }
  }
  out["per_scan"] = per_scan;
  out["mapping"] = {{"logs", f.logs},
                    {"order", "log by log, each log's scans in order, one scan per batch"},
                    {"registration", !f.no_registration},
                    {"voxel_size", voxel_size},
                    {"scans", mapped.scans},
                    {"stored", mapped.stored},
                    {"registrations_tried", mapped.registrations_tried},
                    {"registrations_applied", mapped.registrations_applied},
                    {"scans_moved", mapped.scans_moved},
                    {"refused", mapped.refused}};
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
  std::string world_seeds;  // generated worlds instead of the scenario's
};

// Truth: the labels of the rendered frames (the learning phase's examples).
int learn(const LearnFlags& f) {
  SimLearningOptions options;
  options.frames = f.frames;
  int used = 0;
  const auto knowledge =
      f.world_seeds.empty()
          ? learn_from_sim(load_scenario_world(load_scenario(f.scenario)), options, &used)
          : learn_from_generated_worlds(parse_seed_range(f.world_seeds, "--world-seeds"), f.frames,
                                        options, &used);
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
  GeneratedEvalFlags generated;
  bool no_floor_fit = false;
};

}  // namespace

std::vector<Command> add_eval_commands(CLI::App& app) {
  auto map_path = std::make_shared<std::string>();
  auto mf = std::make_shared<WorldFlags>();
  auto* ev =
      app.add_subcommand("eval",
                         "a fused map against the true surfaces (RMS, thickness, completeness, "
                         "offset) and, with --store, the scans' absolute pose error");
  ev->add_option("--map", *map_path, "map file (.ply or .pcd)")
      ->required()
      ->check(CLI::ExistingFile);
  add_world_flags(ev, *mf, "scenario YAML: completeness counts only what its stations could see");
  auto store_path = std::make_shared<std::string>();
  ev->add_option("--store", *store_path,
                 "the master's scan store (SQLite): score every stored scan's pose against the "
                 "scenario's true station poses")
      ->check(CLI::ExistingFile);

  auto ml = std::make_shared<MapLogsFlags>();
  auto* mlc = app.add_subcommand(
      "map-logs",
      "the master's mapping of scan logs without DDS (one log after the other), scored as eval "
      "--store: writes OUT.db (scan store) and OUT.ply (map)");
  mlc->add_option("--scenario", ml->world.scenario, "scenario YAML: the truth of the evaluation")
      ->required()
      ->check(CLI::ExistingFile);
  mlc->add_option("--logs", ml->logs, "scan logs (MCAP), mapped in this order")
      ->required()
      ->check(CLI::ExistingFile);
  mlc->add_option("--out", ml->out, "output prefix: OUT.db and OUT.ply")->required();
  mlc->add_option("--voxel-size", ml->voxel_size, "map voxel size, m (default: from range noise)")
      ->check(cli::finite_positive());
  mlc->add_option("--range-noise", ml->range_noise, "range noise 1-sigma, m (for the voxel size)")
      ->check(cli::finite_positive());
  mlc->add_flag("--no-registration", ml->no_registration,
                "fuse every scan at the pose its slave sent (the raw odometry)");
  // The master's mapping options, defaults as the master's (mapping/scan_mapper.h).
  auto& mo = ml->mapper;
  mlc->add_option("--neighbours", mo.neighbours, "scans each scan is registered to");
  mlc->add_option("--min-overlap", mo.min_overlap, "least overlap of a candidate");
  mlc->add_option("--coarse-d-max", mo.coarse_d_max, "D_max of the coarse stages, m");
  mlc->add_option("--refine-rounds", mo.refine_rounds, "re-registration rounds per scan");
  mlc->add_option("--max-registrations", mo.max_registrations, "registrations per scan");
  mlc->add_option("--reregister-translation", mo.reregister_translation, "m");
  mlc->add_option("--min-inlier-ratio", mo.gate.min_inlier_ratio, "gate");
  mlc->add_option("--chi-square", mo.gate.chi_square_threshold, "gate");
  mlc->add_option("--d-max-final", mo.registration.d_max_final, "m");
  mlc->add_option("--kernel-scale", mo.registration.kernel_scale, "m");
  mlc->add_option("--max-iterations", mo.registration.max_iterations, "fine stage");
  mlc->add_option("--coarse-iterations", mo.coarse_iterations, "per coarse stage");
  mlc->add_option("--registration-max-range", mo.registration_max_range,
                  "m: farther points take no part in registration (0: all)");
  mlc->add_option("--loss-scale", mo.graph.registration_loss_scale, "graph Cauchy scale");
  mlc->add_option("--min-translation-sigma", mo.graph.min_translation_sigma, "graph floor, m");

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
      ->check(cli::finite_positive());

  auto xf = std::make_shared<ExtractorFlags>();
  auto* evl = app.add_subcommand(
      "eval-landmarks", "the master's landmark extractor on rendered frames: precision, recall");
  evl->add_option("--frames", xf->frames, "frames (half day, half night)")
      ->check(cli::finite_positive());
  evl->add_option("--seed", xf->seed, "poses and noise");
  evl->add_option("--scenario", xf->scenario, "scenario whose world is rendered")
      ->check(CLI::ExistingFile);
  evl->add_option("--knowledge", xf->knowledge,
                  "landmark knowledge (default: the shipped one; learned when absent)");
  evl->add_option("--dump-errors", xf->dump_dir,
                  "folder: write every frame with a miss or a false positive as a PNG");
  evl->add_option("--world-seeds", xf->generated.score_seeds,
                  "A-B: score on generated worlds A..B (generate-world) instead of the scenario");
  evl->add_option("--learn-seeds", xf->generated.learn_seeds,
                  "C-D: learn the knowledge on generated worlds C..D (never overlapping the "
                  "scored ones) instead of --knowledge");
  evl->add_option("--free-frames", xf->generated.free_frames,
                  "landmark-free frames per generated world (false positives per frame)")
      ->check(cli::finite_non_negative());
  evl->add_flag("--no-floor-fit", xf->no_floor_fit,
                "the extractor takes gravity and height from the given pose, not the floor it "
                "sees");
  evl->add_option("--learn-frames", xf->generated.learn_frames, "frames per learning world")
      ->check(cli::finite_positive());
  evl->add_option("--pose-error", xf->generated.pose_error,
                  "DEG,M: pitch (degrees) and height (metres) error on the pose the extractor "
                  "is given, signs drawn per frame");

  auto nf = std::make_shared<LearnFlags>();
  auto* lrn = app.add_subcommand("learn", "learn the landmark models from labelled sim frames");
  lrn->add_option("--scenario", nf->scenario, "scenario whose world is rendered")
      ->check(CLI::ExistingFile);
  lrn->add_option("--frames", nf->frames, "labelled frames (per world with --world-seeds)")
      ->check(cli::finite_positive());
  lrn->add_option("--world-seeds", nf->world_seeds,
                  "A-B: learn on generated worlds A..B (generate-world) instead of the scenario");
  lrn->add_option("--out", nf->out, "knowledge file to write (YAML)");

  return {
      {ev, [map_path, mf, store_path] { return eval_map(*map_path, *mf, *store_path); }},
      {mlc, [ml] { return map_logs_command(*ml); }},
      {elm, [landmarks_path, lf, gate] { return eval_landmark_map(*landmarks_path, *lf, *gate); }},
      {evl,
       [xf, evl] {
         if (!xf->generated.score_seeds.empty()) {
           GeneratedEvalFlags g = xf->generated;
           g.frames = evl->count("--frames") ? xf->frames : g.frames;
           g.seed = xf->seed;
           g.floor_fit = !xf->no_floor_fit;
           g.dump_dir = xf->dump_dir;
           if (g.learn_seeds.empty()) g.knowledge_path = xf->knowledge;
           return run_eval_landmarks_generated(g, std::cout);
         }
         if (!xf->generated.learn_seeds.empty() || evl->count("--pose-error") ||
             evl->count("--free-frames")) {
           std::cout << nlohmann::json{{"error",
                                        "--learn-seeds, --pose-error and --free-frames need "
                                        "--world-seeds"}}
                            .dump()
                     << "\n";
           return 1;
         }
         return run_eval_landmarks(
             xf->frames, xf->seed, load_scenario(xf->scenario).world_path,
             std::filesystem::exists(xf->knowledge) ? xf->knowledge : std::string(), xf->dump_dir,
             std::cout);
       }},
      {lrn, [nf] { return learn(*nf); }}};
}

}  // namespace comap::sim
