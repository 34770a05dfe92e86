// comap-slave: publishes the scans of one robot (replayed from an MCAP log or simulated
// live), keeps each until the master acknowledges it, and sends a status heartbeat.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstring>
#include <fstream>
#include <memory>
#include <thread>

#include "dds/bounded_string.h"
#include "dds/cli_options.h"
#include "dds/endpoints.h"
#include "dds/large_samples.h"
#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "dds/shutdown.h"
#include "dds/waitset.h"
#include "range/row_triangulation.h"
#include "rosi_simulator.h"
#include "scan_outbox.h"
#include "scan_processor.h"
#include "scenario.h"
#include "simulated_slave.h"

namespace {

using namespace comap;
using Steady = std::chrono::steady_clock;

// One scan ready to publish: either a sample decoded from a log or a simulated record.
struct OutgoingScan {
  dds::ScanSample sample;
  std::unique_ptr<dds::WireScan> wire;
  comap_msg_Scan& msg() { return sample ? *sample : wire->msg(); }
};

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual std::optional<OutgoingScan> next() = 0;
  virtual std::size_t total() const = 0;
};

class ReplaySource : public ScanSource {
 public:
  // The whole log is checked first, so a corrupt one fails before anything is published.
  explicit ReplaySource(const std::string& path) : total_(dds::count_scans(path)), reader_(path) {}
  std::optional<OutgoingScan> next() override {
    OutgoingScan out;
    out.sample = reader_.next();
    if (!out.sample) return std::nullopt;
    return out;
  }
  std::size_t total() const override { return total_; }

 private:
  std::size_t total_;
  dds::ScanLogReader reader_;
};

class SimSource : public ScanSource {
 public:
  SimSource(const std::string& scenario_path, const std::string& robot_id,
            const std::string& models_path)
      : processor_(slave::load_feature_models(models_path), slave::SlaveCamera::above_scanner()),
        scenario_(sim::load_scenario(scenario_path)),
        world_(sim::load_scenario_world(scenario_)),
        robot_(scenario_.robot(robot_id)),
        stations_(sim::robot_stations(scenario_, robot_)),
        start_(comap::now()) {}
  std::optional<OutgoingScan> next() override {
    if (index_ >= stations_.size()) return std::nullopt;
    const auto seq = static_cast<std::uint32_t>(index_);
    const scan::ScanRecord record = sim::simulate_station_scan(
        scenario_, world_, robot_, stations_[index_++], seq, start_, processor_);
    OutgoingScan out;
    out.wire = std::make_unique<dds::WireScan>(record);
    return out;
  }
  std::size_t total() const override { return stations_.size(); }

 private:
  slave::ScanProcessor processor_;
  sim::Scenario scenario_;
  sim::World world_;
  sim::RobotSpec robot_;
  std::vector<sim::Station> stations_;
  Stamp start_;
  std::size_t index_ = 0;
};

struct SlaveOptions {
  std::string robot_id;
  std::size_t window = 32;  // scans in flight before waiting for acknowledgements
  double rate_hz = 0;       // 0: as fast as acknowledgements allow
  bool exit_when_done = false;
  double status_period = 1.0;
  std::string report_path;  // JSON summary of the acknowledgements, written at exit
  range::TriangulationOptions triangulation;  // the row-ordered mesh of each scan
};

int run_slave(const dds::DomainOptions& domain, const SlaveOptions& options, ScanSource& source,
              dds::ShutdownSignal& shutdown) {
  dds::Participant participant(domain);
  dds::Writer<comap_msg_Scan> scans(participant, dds::scan_qos());
  dds::Reader<comap_msg_ScanAck> acks(participant, dds::reliable_qos());
  dds::Writer<comap_msg_SlaveStatus> status(participant, dds::status_qos());
  dds::WaitSet waitset(participant);
  waitset.attach_data(acks.get());
  const auto wake_on_shutdown = shutdown.on_request([&] { waitset.wake(); });

  slave::ScanOutbox outbox;
  comap_msg_Pose last_pose = dds::to_wire(Eigen::Isometry3d::Identity());
  bool source_done = false;
  auto next_publish = Steady::now();
  auto next_status = Steady::now();
  const auto period = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(options.rate_hz > 0 ? 1.0 / options.rate_hz : 0.0));
  const std::size_t total = source.total();
  spdlog::info("{}: {} scans to send", options.robot_id, total);

  auto send_status = [&] {
    comap_msg_SlaveStatus s{};
    dds::copy_bounded(s.robot_id, options.robot_id);
    s.stamp = to_nanoseconds(comap::now());
    s.T_world_robot = last_pose;
    s.state =
        source_done && outbox.pending() == 0 ? comap_msg_SLAVE_DONE : comap_msg_SLAVE_REPLAYING;
    s.battery = 1.0f;
    s.scans_sent = static_cast<std::uint32_t>(outbox.published_count());
    s.scans_pending = static_cast<std::uint32_t>(outbox.pending());
    status.write(s);
  };

  while (!shutdown.requested()) {
    while (!source_done && outbox.pending() < options.window && Steady::now() >= next_publish) {
      auto scan = source.next();
      if (!scan) {
        source_done = true;
        break;
      }
      comap_msg_Scan& msg = scan->msg();
      dds::copy_bounded(msg.robot_id, options.robot_id);  // a log may be replayed as any robot
      if (msg.mesh.edge_factor == 0) {
        // Send how this slave meshes the scan, so the master rebuilds exactly that mesh.
        msg.mesh.edge_factor = options.triangulation.edge_factor;
        msg.mesh.range_noise = options.triangulation.range_noise;
        msg.mesh.noise_factor = options.triangulation.noise_factor;
        msg.mesh.close_half_turn = options.triangulation.close_half_turn;
      }
      scans.write(msg);
      outbox.published(msg.seq);
      last_pose = msg.T_world_robot;
      next_publish += period;
      if (period.count() == 0) next_publish = Steady::now();
    }
    if (source_done && outbox.pending() == 0 && options.exit_when_done) break;

    waitset.wait(period.count() > 0 ? 0.05 : 0.2);
    acks.take_each([&](const comap_msg_ScanAck& ack, const dds_sample_info_t&) {
      if (std::strncmp(ack.robot_id, options.robot_id.c_str(), sizeof ack.robot_id) != 0) return;
      const scan::AckStatus kind = ack.status == comap_msg_ACK_STORED ? scan::AckStatus::stored
                                   : ack.status == comap_msg_ACK_DUPLICATE
                                       ? scan::AckStatus::duplicate
                                       : scan::AckStatus::rejected;
      if (outbox.acknowledge(ack.seq, kind) != slave::AckEffect::completed) return;
      if (kind == scan::AckStatus::rejected)
        spdlog::warn("{}: scan {} rejected by the master: {}", options.robot_id, ack.seq,
                     ack.reason);
      // Acknowledged: release it from the writer's transient-local history.
      comap_msg_Scan key{};
      dds::copy_bounded(key.robot_id, options.robot_id);
      key.seq = ack.seq;
      scans.unregister(key);
      const auto done = outbox.stored() + outbox.duplicates() + outbox.rejected();
      if (done % 10 == 0 || done == total)
        spdlog::info("{}: {}/{} scans acknowledged", options.robot_id, done, total);
    });
    if (Steady::now() >= next_status) {
      send_status();
      next_status = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                        std::chrono::duration<double>(options.status_period));
    }
  }
  send_status();
  status.flush();  // the final heartbeat ("done") must leave before the process does
  spdlog::info("{}: {} published, {} stored, {} already stored, {} rejected, {} pending",
               options.robot_id, outbox.published_count(), outbox.stored(), outbox.duplicates(),
               outbox.rejected(), outbox.pending());
  if (!options.report_path.empty()) {
    std::ofstream report(options.report_path);
    report << "{\"robot\": \"" << options.robot_id << "\", \"scans\": " << total
           << ", \"published\": " << outbox.published_count() << ", \"stored\": " << outbox.stored()
           << ", \"already_stored\": " << outbox.duplicates()
           << ", \"rejected\": " << outbox.rejected()
           << ", \"repeated_acks\": " << outbox.repeated_acks()
           << ", \"pending\": " << outbox.pending() << "}\n";
    if (!report) spdlog::error("cannot write report {}", options.report_path);
  }
  if (outbox.rejected() > 0) return 3;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dds::ShutdownSignal shutdown;  // first: every later thread inherits the blocked signals
  dds::tune_allocator_for_large_samples();
  CLI::App app{"comap-slave: publishes one robot's range scans to the master"};
  dds::DomainOptions domain;
  SlaveOptions options;
  std::string replay, scenario;
  dds::add_domain_options(app, domain);
  app.add_option("--id", options.robot_id, "robot id")->required();
  auto* replay_opt = app.add_option("--replay", replay, "replay the scans of this MCAP log")
                         ->check(CLI::ExistingFile);
  auto* sim_opt =
      app.add_option("--sim", scenario, "simulate this robot's scans live from a scenario")
          ->check(CLI::ExistingFile);
  replay_opt->excludes(sim_opt);
  app.add_option("--rate", options.rate_hz, "scans per second (default: unpaced)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--window", options.window, "scans in flight before waiting for acknowledgements")
      ->check(CLI::PositiveNumber);
  app.add_flag("--exit-when-done", options.exit_when_done,
               "exit once every scan is acknowledged (default: keep sending status until SIGINT)");
  std::string models = COMAP_SOURCE_ROOT "/slave/models/features.yaml";
  app.add_option("--feature-models", models, "feature models for --sim (YAML)")
      ->check(CLI::ExistingFile);
  app.add_option("--mesh-edge-factor", options.triangulation.edge_factor,
                 "triangulation: allowed stretch of the point spacing (see row_triangulation.h)")
      ->check(CLI::Range(1.0, 50.0));
  app.add_option("--report", options.report_path,
                 "write a JSON summary of the acknowledgements here");
  CLI11_PARSE(app, argc, argv);
  if (replay.empty() && scenario.empty()) {
    std::fprintf(stderr, "comap-slave: one of --replay LOG or --sim SCENARIO is required\n");
    return 2;
  }
  std::unique_ptr<ScanSource> source;
  try {
    if (!replay.empty())
      source = std::make_unique<ReplaySource>(replay);
    else
      source = std::make_unique<SimSource>(scenario, options.robot_id, models);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", options.robot_id, e.what());
    return 2;
  }
  try {
    return run_slave(domain, options, *source, shutdown);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", options.robot_id, e.what());
    return 1;
  }
}
