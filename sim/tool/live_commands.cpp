// comap-sim slave | stereo-camera: the simulated sensors as participants of a live domain. The
// slave runs the real slave node (slave/node) over the simulated scanner; the stereo camera
// publishes on comap/stereo as a camera driver would.
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "commands.h"
#include "dds/cli_checks.h"
#include "dds/cli_options.h"
#include "dds/endpoints.h"
#include "dds/shutdown.h"
#include "dds/stereo_convert.h"
#include "process/data_files.h"
#include "scenario.h"
#include "simulated_scan_source.h"
#include "simulated_stereo_camera.h"
#include "slave_process.h"

namespace comap::sim {

dds::ShutdownSignal& shutdown_signal();  // comap_sim_main.cpp

namespace {

using Steady = std::chrono::steady_clock;

struct SlaveFlags {
  slave::SlaveNodeOptions node;
  std::string report, scenario;
  std::string models = process::data_file("slave/models/features.yaml");
};

int simulated_slave(const SlaveFlags& f) {
  SimulatedScanSource source(f.scenario, f.node.robot_id, f.models);
  return slave::run_slave_process(f.node, source, f.report, shutdown_signal());
}

struct CameraFlags {
  dds::DomainOptions domain;
  std::string scenario, camera_id = "master";
  int frames = 40;
  std::uint64_t seed = 7;
  double rate_hz = 0, wait_s = 60;
};

// Waits for the master's reader, publishes every frame (paced at rate_hz, or as fast as they
// render), then waits until the reader acknowledged them all.
int stereo_camera(const CameraFlags& f) {
  const World world = load_scenario_world(load_scenario(f.scenario));
  SimulatedStereoCamera camera(world, f.frames, f.seed);
  dds::Participant participant(f.domain);
  dds::Writer<comap_msg_StereoFrame> writer(participant, dds::stereo_qos());
  auto& shutdown = shutdown_signal();
  const auto deadline = Steady::now() + std::chrono::duration<double>(f.wait_s);
  while (writer.matched_readers() == 0 && !shutdown.requested()) {
    if (Steady::now() > deadline) {
      spdlog::error("stereo camera: no reader on comap/stereo within {} s", f.wait_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto period = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(f.rate_hz > 0 ? 1.0 / f.rate_hz : 0.0));
  auto due = Steady::now();
  std::size_t sent = 0;
  while (!shutdown.requested()) {
    std::this_thread::sleep_until(due);
    due += period;
    const auto shot = camera.next(to_nanoseconds(comap::now()));
    if (!shot) break;
    writer.write(dds::WireStereoFrame(shot->frame, f.camera_id).msg());
    ++sent;
  }
  // Stopped by a signal, the camera's run is over whatever the reader took: a short wait for
  // the frames in flight, and a clean exit. Run to its end, every frame must be acknowledged.
  const bool interrupted = shutdown.requested();
  const bool delivered = writer.wait_for_acks(interrupted ? 2.0 : 10.0);
  spdlog::info("stereo camera {}: {} of {} frames sent{}{}", f.camera_id, sent, camera.frames(),
               interrupted ? " (stopped by a signal)" : "",
               delivered ? "" : " (not all acknowledged)");
  return delivered || interrupted ? 0 : 1;
}

}  // namespace

std::vector<Command> add_live_commands(CLI::App& app) {
  auto sf = std::make_shared<SlaveFlags>();
  auto* sl = app.add_subcommand("slave",
                                "one simulated slave on a live domain (the slave node "
                                "over the simulated RoSi and camera)");
  slave::add_slave_flags(*sl, sf->node, sf->report);
  sl->add_option("--scenario", sf->scenario, "the scenario whose robot --id this is")
      ->required()
      ->check(CLI::ExistingFile);
  sl->add_option("--feature-models", sf->models, "the slave's feature models (YAML)")
      ->check(CLI::ExistingFile);

  auto cf = std::make_shared<CameraFlags>();
  auto* cam = app.add_subcommand(
      "stereo-camera", "the master's simulated stereo camera, publishing on comap/stereo");
  dds::add_domain_options(*cam, cf->domain);
  cam->add_option("--scenario", cf->scenario, "scenario YAML (its world)")
      ->required()
      ->check(CLI::ExistingFile);
  cam->add_option("--frames", cf->frames, "frames (half day, half night)")
      ->check(cli::finite_positive());
  cam->add_option("--seed", cf->seed, "survey poses and sensor noise");
  cam->add_option("--rate", cf->rate_hz, "frames per second (default: as fast as they render)")
      ->check(cli::finite_non_negative());
  cam->add_option("--camera-id", cf->camera_id, "the camera's id on comap/stereo");
  cam->add_option("--wait", cf->wait_s, "seconds to wait for the master's reader")
      ->check(cli::finite_positive());
  return {{sl, [sf] { return simulated_slave(*sf); }}, {cam, [cf] { return stereo_camera(*cf); }}};
}

}  // namespace comap::sim
