// A scenario file (comap-sim --scenario) through parse_scenario, then every robot's stations
// (robot_stations: the drive between them, the odometry and the pose noise), which is what
// every command does next with a scenario. The world it names is not read (fuzz_world).
#include "fuzz_config.h"
#include "scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return comap::fuzz::parse_config(data, size, [](const std::string& text) {
    const comap::sim::Scenario sc =
        comap::sim::parse_scenario(text, comap::fuzz::kSource, "/nonexistent");
    for (const auto& robot : sc.robots) comap::sim::robot_stations(sc, robot);
  });
}
