#pragma once
// The subcommands of comap-sim, one registration function per group: each adds its
// subcommands (with their flags) to the app and returns what to run when one was chosen.
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace comap::sim {

struct Command {
  CLI::App* app;
  std::function<int()> run;
};

// record, record-stereo, info, import-3dtk: the shipped logs, how to read them, 3DTK data as logs.
std::vector<Command> add_log_commands(CLI::App& app);
// slave, stereo-camera: the simulated sensors as live participants of a DDS domain.
std::vector<Command> add_live_commands(CLI::App& app);
// eval, map-logs, eval-landmark-map, eval-landmarks, learn: the robots' results against the truth.
std::vector<Command> add_eval_commands(CLI::App& app);
// explore, explore-bench: the cooperation loop in simulated time, scored against the world.
std::vector<Command> add_explore_commands(CLI::App& app);

// generate-world: a world of the generated family (world_generator.h) as a world file.
std::vector<Command> add_world_commands(CLI::App& app);

// Logs and the simulated stereo stream carry stamps from a fixed epoch, so a re-recorded log
// is byte-identical.
inline constexpr std::int64_t kScenarioEpochNs = 1'767'225'600'000'000'000;  // 2026-01-01Z

}  // namespace comap::sim
