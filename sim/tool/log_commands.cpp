// comap-sim record | record-stereo | info | import-3dtk.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dds/cdr_log.h"
#include "dds/cli_checks.h"
#include "dds/scan_log.h"
#include "dds/stereo_convert.h"
#include "feature_model.h"
#include "import_3dtk_log.h"
#include "process/data_files.h"
#include "scan_processor.h"
#include "scenario.h"
#include "simulated_slave.h"
#include "simulated_stereo_camera.h"

namespace comap::sim {

namespace {

namespace fs = std::filesystem;

struct RecordFlags {
  std::string scenario, out_dir = "sim/logs";
  std::vector<std::string> robots;
  std::string models = process::data_file("slave/models/features.yaml");
  bool no_camera = false;
};

// One log per robot; each scan processed as the slave would (camera texture, features, mesh
// recipe). Written under a temporary name first: a crash never leaves a half-written log.
int record(const RecordFlags& f) {
  const Scenario scenario = load_scenario(f.scenario);
  const World world = load_scenario_world(scenario);
  slave::ScanProcessor processor(slave::load_feature_models(f.models),
                                 slave::SlaveCamera::above_scanner());
  fs::create_directories(f.out_dir);
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& robot : scenario.robots) {
    if (!f.robots.empty() &&
        std::find(f.robots.begin(), f.robots.end(), robot.id) == f.robots.end())
      continue;
    const std::string path = (fs::path(f.out_dir) / (robot.id + ".mcap")).string();
    std::size_t features = 0;
    {
      dds::ScanLogWriter log(path + ".partial");
      std::uint32_t seq = 0;
      for (const Station& station : robot_stations(scenario, robot)) {
        const scan::ScanRecord record =
            simulate_station_scan(scenario, world, robot, station, seq++,
                                  from_nanoseconds(kScenarioEpochNs), processor, !f.no_camera);
        features += record.features.size();
        log.write(record);
      }
      log.close();
    }
    fs::rename(path + ".partial", path);
    summary.push_back({{"robot", robot.id},
                       {"log", path},
                       {"scans", dds::count_scans(path)},
                       {"features", features},
                       {"bytes", fs::file_size(path)}});
  }
  std::cout << summary.dump(2) << "\n";
  return 0;
}

struct StereoLogFlags {
  std::string scenario, out = "stereo.mcap";
  int frames = 20;
  std::uint64_t seed = 1;
};

// The master's stereo stream at 10 Hz stamps; each frame also carries its truth (truth_json),
// which only evaluations read.
int record_stereo(const StereoLogFlags& f) {
  const World world = load_scenario_world(load_scenario(f.scenario));
  SimulatedStereoCamera camera(world, f.frames, f.seed);
  {
    dds::CdrLogWriter<comap_msg_StereoFrame> log(f.out + ".partial");
    std::int64_t stamp = kScenarioEpochNs;
    while (auto shot = camera.next(stamp)) {
      dds::WireStereoFrame wire(shot->frame, "master");
      comap_msg_StereoFrame msg = wire.msg();
      const std::string truth = truth_json(shot->rendered.truth).dump();
      msg.truth_json = const_cast<char*>(truth.c_str());
      log.write(msg, msg.stamp);
      stamp += 100'000'000;
    }
    log.close();
  }
  fs::rename(f.out + ".partial", f.out);
  std::cout << nlohmann::json{{"log", f.out},
                              {"frames", camera.frames()},
                              {"bytes", fs::file_size(f.out)}}
                   .dump(2)
            << "\n";
  return 0;
}

int info(const std::string& log_path) {
  dds::ScanLogReader reader(log_path);
  nlohmann::json scans = nlohmann::json::array();
  while (auto sample = reader.next())
    scans.push_back({{"robot", sample->robot_id},
                     {"seq", sample->seq},
                     {"stamp_ns", sample->stamp},
                     {"rows", sample->image.rows},
                     {"cols", sample->image.cols}});
  std::cout << nlohmann::json{{"log", log_path}, {"scans", scans.size()}, {"entries", scans}}.dump(
                   2)
            << "\n";
  return 0;
}

struct ImportFlags {
  std::string dir, out, robot = "3dtk";
  std::string models = process::data_file("slave/models/features.yaml");
};

// A 3DTK directory as one robot's scan log (sim/harness/import_3dtk_log.h), stamped from the
// scenario epoch at 1 s per scan.
int import_3dtk(const ImportFlags& f) {
  slave::ScanProcessor processor(slave::load_feature_models(f.models),
                                 slave::SlaveCamera::above_scanner());
  Import3dtkLogOptions options;
  options.robot_id = f.robot;
  options.epoch_ns = kScenarioEpochNs;
  const auto scans = import_3dtk_log(f.dir, f.out, processor, options);
  nlohmann::json entries = nlohmann::json::array();
  for (const auto& s : scans)
    entries.push_back({{"source", s.source},
                       {"rows", s.rows},
                       {"cols", s.cols},
                       {"valid_points", s.valid_points},
                       {"fit_rms_mm", std::round(s.fit_rms_m * 1e6) / 1e3}});
  std::cout << nlohmann::json{{"log", f.out},
                              {"robot", f.robot},
                              {"scans", scans.size()},
                              {"bytes", fs::file_size(f.out)},
                              {"entries", entries}}
                   .dump(2)
            << "\n";
  return 0;
}

}  // namespace

std::vector<Command> add_log_commands(CLI::App& app) {
  auto rf = std::make_shared<RecordFlags>();
  auto* rec = app.add_subcommand("record", "record one MCAP scan log per robot of a scenario");
  rec->add_option("--scenario", rf->scenario, "scenario YAML")
      ->required()
      ->check(CLI::ExistingFile);
  rec->add_option("--out", rf->out_dir, "output folder (one ROBOT.mcap each)");
  rec->add_option("--robot", rf->robots, "record only these robots");
  rec->add_option("--feature-models", rf->models, "the slave's feature models (YAML)")
      ->check(CLI::ExistingFile);
  rec->add_flag("--no-camera", rf->no_camera, "no slave camera: no texture, no features");

  auto sf = std::make_shared<StereoLogFlags>();
  auto* rst = app.add_subcommand("record-stereo", "record the master's simulated stereo stream");
  rst->add_option("--scenario", sf->scenario, "scenario YAML (its world)")
      ->required()
      ->check(CLI::ExistingFile);
  rst->add_option("--out", sf->out, "output MCAP file");
  rst->add_option("--frames", sf->frames, "stereo pairs (half day, half night)")
      ->check(cli::finite_positive());
  rst->add_option("--seed", sf->seed, "survey poses and sensor noise");

  auto log_path = std::make_shared<std::string>();
  auto* inf = app.add_subcommand("info", "list the scans in a log");
  inf->add_option("--log", *log_path, "MCAP scan log")->required()->check(CLI::ExistingFile);

  auto imf = std::make_shared<ImportFlags>();
  auto* imp = app.add_subcommand(
      "import-3dtk", "a 3DTK scan directory (scanNNN.3d + .pose) as a scan log slaves replay");
  imp->add_option("DIR", imf->dir, "3DTK scan directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  imp->add_option("--out", imf->out, "output MCAP scan log")->required();
  imp->add_option("--robot", imf->robot, "robot id of the scans (a replaying slave sends its own)");
  imp->add_option("--feature-models", imf->models, "the slave's feature models (YAML)")
      ->check(CLI::ExistingFile);
  return {{rec, [rf] { return record(*rf); }},
          {imp, [imf] { return import_3dtk(*imf); }},
          {rst, [sf] { return record_stereo(*sf); }},
          {inf, [log_path] { return info(*log_path); }}};
}

}  // namespace comap::sim
