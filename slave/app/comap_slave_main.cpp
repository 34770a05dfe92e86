// comap-slave: publishes the scans of one robot, replayed from an MCAP log, keeps each in its
// durable outbox (--outbox) until the master acknowledges it, and sends a status heartbeat. Flags
// and wiring only; the node is slave/node/slave_node.h. (The simulated scanner is comap-sim slave.)
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "dds/large_samples.h"
#include "dds/shutdown.h"
#include "replay_source.h"
#include "slave_process.h"

int main(int argc, char** argv) {
  using namespace comap;
  dds::ShutdownSignal shutdown;  // first: every later thread inherits the blocked signals
  dds::tune_allocator_for_large_samples();
  CLI::App app{"comap-slave: publishes one robot's range scans to the master"};
  slave::SlaveNodeOptions options;
  std::string replay, report_path;
  slave::add_slave_flags(app, options, report_path);
  // Checked after parsing, so that a misspelt flag is reported as such first.
  app.add_option("--replay", replay, "replay the scans of this MCAP log (required)")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  if (replay.empty()) {
    std::fprintf(stderr,
                 "comap-slave: --replay LOG is required (simulated scans: comap-sim slave)\n");
    return 2;
  }
  std::unique_ptr<slave::ScanSource> source;
  try {
    source = std::make_unique<slave::ReplaySource>(replay);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", options.robot_id, e.what());
    return 2;
  }
  try {
    return slave::run_slave_process(options, *source, report_path, shutdown);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", options.robot_id, e.what());
    return 1;
  }
}
