// comap-master: receives scans, validates, stores durably, acknowledges, fuses them into the
// global voxel map, maps landmarks from its stereo camera and answers map queries. Flags and
// wiring only; the node is master/node/master_node.h, the cores live in master/lib.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "dds/cli_checks.h"
#include "dds/cli_options.h"
#include "dds/large_samples.h"
#include "dds/shutdown.h"
#include "fleet_config.h"
#include "landmarks/landmark_knowledge_io.h"
#include "map/voxel_map.h"
#include "master_node.h"
#include "process/data_files.h"
#include "text/printable.h"

namespace {

using namespace comap;

struct StereoFlags {
  bool topic = false;
  std::string camera_id = "master", log_path;
  double rate_hz = 0;
  std::string knowledge_path = process::data_file("master/models/landmarks.yaml");
};

std::unique_ptr<master::LandmarkMapper> landmark_mapper(const std::string& knowledge_path) {
  if (!std::filesystem::exists(knowledge_path))
    throw std::runtime_error("no landmark knowledge at '" + knowledge_path +
                             "': give --knowledge (comap-sim learn writes one)");
  return std::make_unique<master::LandmarkMapper>(
      master::landmarks::LandmarkExtractor(master::landmarks::load_knowledge(knowledge_path)));
}

// The fleet's robots may send scans; without a fleet any well-formed id may.
master::ValidationLimits limits_of(const std::string& fleet_path, double* range_noise) {
  master::ValidationLimits limits;
  if (fleet_path.empty()) {
    spdlog::warn("no --fleet given: scans from any well-formed robot id are accepted");
    return limits;
  }
  const auto fleet = master::load_fleet_config(fleet_path);
  for (const auto& robot : fleet.robots) limits.allowed_robots.insert(robot.id);
  *range_noise = fleet.range_noise;
  spdlog::info("fleet '{}': {} robots", text::escape_for_display(fleet.name), fleet.robots.size());
  return limits;
}

}  // namespace

int main(int argc, char** argv) {
  dds::ShutdownSignal shutdown;  // first: every later thread inherits the blocked signals
  dds::tune_allocator_for_large_samples();
  CLI::App app{"comap-master: registers and fuses the slaves' scans into the global map"};
  master::MasterNodeOptions options;
  std::string fleet_path;
  double voxel_size = 0;
  bool check_config = false;
  StereoFlags stereo;
  dds::add_domain_options(app, options.domain);
  app.add_option("--store", options.store_path, "durable scan store (SQLite file)");
  app.add_option("--fleet", fleet_path, "fleet config: the robots allowed to send scans")
      ->check(CLI::ExistingFile);
  app.add_option("--voxel-size", voxel_size, "map voxel size in metres (default: from range noise)")
      ->check(cli::finite_positive());
  bool no_registration = false;
  app.add_flag("--no-registration", no_registration,
               "fuse every scan at the pose its slave sent (no registration, no pose graph)");
  app.add_flag("--check-config", check_config,
               "load the fleet config and DDS profile, join the domain, print them and exit");
  auto* topic = app.add_flag("--stereo-topic", stereo.topic,
                             "map landmarks from the stereo camera's frames on comap/stereo");
  app.add_option("--stereo-camera", stereo.camera_id, "the camera's id on comap/stereo")
      ->needs(topic);
  app.add_option("--stereo-log", stereo.log_path, "map landmarks from a stereo MCAP log")
      ->check(CLI::ExistingFile)
      ->excludes(topic);
  app.add_option("--stereo-rate", stereo.rate_hz, "frames per second of --stereo-log (0: unpaced)")
      ->check(cli::finite_non_negative());
  app.add_option("--knowledge", stereo.knowledge_path, "the learned landmark models (YAML)");
  double slave_expiry_s = 300;
  app.add_option("--slave-expiry", slave_expiry_s,
                 "seconds after its last heartbeat a slave is dropped from stats")
      ->check(cli::finite_positive());
  app.add_option("--max-slaves", options.slaves.max_slaves,
                 "slaves kept in stats beside the fleet's robots (every slave without --fleet)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
  CLI11_PARSE(app, argc, argv);
  options.slaves.expiry = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(slave_expiry_s));
  if (no_registration) options.mapping.reset();

  try {
    double range_noise = 0.005;
    options.limits = limits_of(fleet_path, &range_noise);
    options.voxel_size = voxel_size > 0 ? voxel_size : map::VoxelMap::voxel_size_for(range_noise);
    if (check_config) {
      dds::Participant participant(options.domain);
      std::printf("{\"ok\": true, \"domain\": %d, \"robots\": %zu, \"voxel_size\": %.4f}\n",
                  static_cast<int>(options.domain.domain_id), options.limits.allowed_robots.size(),
                  options.voxel_size);
      return 0;
    }
    master::MasterNode node(options);
    spdlog::info("store {}: {} scans reloaded (voxel size {:.3f} m, registration {})",
                 options.store_path, node.reloaded_scans(), options.voxel_size,
                 options.mapping ? "on" : "off");
    if (stereo.topic || !stereo.log_path.empty()) {
      auto source = stereo.topic ? master::topic_stereo(node.participant(), stereo.camera_id)
                                 : master::logged_stereo(stereo.log_path, stereo.rate_hz);
      node.start_stereo(landmark_mapper(stereo.knowledge_path), std::move(source));
      spdlog::info("landmarks from {}",
                   stereo.topic ? "comap/stereo camera " + stereo.camera_id : stereo.log_path);
    }
    const auto stop_on_signal = shutdown.on_request([&] { node.stop(); });
    spdlog::info("listening on domain {}", options.domain.domain_id);
    node.run();
    const auto stats = node.stats();
    spdlog::info("shutting down: {} scans fused, {} voxels", stats.value("scans", 0),
                 stats.value("voxels", 0));
  } catch (const std::exception& e) {
    spdlog::error("{}", text::escape_for_display(e.what()));
    return 1;
  }
  return 0;
}
