// comap-sim: the simulator's command line. Offline: record scan and stereo logs, evaluate maps
// and the landmark extractor against the world's truth, learn landmark knowledge. Live: a
// simulated slave or the master's simulated stereo camera on a DDS domain. Flags and dispatch
// only; the commands are in sim/tool/*_commands.cpp.
#include <cstdio>
#include <cstdlib>

#include "commands.h"
#include "dds/large_samples.h"
#include "dds/shutdown.h"

namespace comap::sim {

dds::ShutdownSignal& shutdown_signal() {
  static dds::ShutdownSignal signal;
  return signal;
}

}  // namespace comap::sim

int main(int argc, char** argv) {
  using namespace comap;
  auto& shutdown = sim::shutdown_signal();  // first: every later thread inherits the blocked mask
  dds::tune_allocator_for_large_samples();
  CLI::App app{"comap-sim: simulated worlds, robots' sensors, logs and evaluations"};
  app.require_subcommand(1);
  std::vector<sim::Command> commands;
  for (auto group : {sim::add_log_commands, sim::add_live_commands, sim::add_eval_commands,
                     sim::add_explore_commands, sim::add_world_commands})
    for (auto& c : group(app)) commands.push_back(std::move(c));
  CLI11_PARSE(app, argc, argv);
  // The live commands end on SIGINT/SIGTERM themselves; an offline one simply stops (its
  // outputs are written under temporary names and renamed when complete).
  const bool live = app.got_subcommand("slave") || app.got_subcommand("stereo-camera");
  const auto abort_offline = shutdown.on_request([live] {
    if (!live) std::_Exit(130);
  });
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comap-sim: %s\n", e.what());
    return 1;
  }
  return 2;
}
