// Every shipped world and scenario loads, and the office scenario is what the demo needs.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "geometry/pose.h"
#include "rosi_simulator.h"
#include "scenario.h"
#include "world.h"

namespace comap::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> yaml_files(const std::string& folder) {
  std::vector<std::string> out;
  const fs::path dir = fs::path(COMAP_SOURCE_ROOT) / folder;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".yaml") out.push_back(entry.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedFiles, EveryWorldLoads) {
  const auto files = yaml_files("sim/worlds");
  ASSERT_FALSE(files.empty());
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const World world = load_world(path);
    EXPECT_FALSE(world.spec().walls.empty());
  }
}

TEST(ShippedFiles, EveryScenarioLoadsWithItsWorld) {
  const auto files = yaml_files("sim/scenarios");
  ASSERT_FALSE(files.empty());
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const Scenario sc = load_scenario(path);
    const World world = load_scenario_world(sc);
    for (const RobotSpec& robot : sc.robots) {
      SCOPED_TRACE(robot.id);
      for (const Station& st : robot_stations(sc, robot)) {
        // Robot and sensor stand in free space inside the footprint, with room around.
        const Eigen::Isometry3d T_ws = st.T_world_robot * robot.T_robot_sensor;
        const Eigen::Vector3d sensor = T_ws.translation();
        EXPECT_FALSE(world.inside_solid(sensor)) << "station " << st.index;
        EXPECT_GT(world.distance_to_surface(sensor), 0.15) << "station " << st.index;
        const Eigen::Vector3d base = st.T_world_robot.translation() + Eigen::Vector3d(0, 0, 0.3);
        EXPECT_GT(world.distance_to_surface(base), 0.25) << "station " << st.index;
      }
    }
  }
}

TEST(ShippedFiles, OfficeScenarioHasThreeRobots) {
  const Scenario sc = load_scenario(std::string(COMAP_SOURCE_ROOT) + "/sim/scenarios/office.yaml");
  ASSERT_EQ(sc.robots.size(), 3u);
  for (const char* id : {"rosi-1", "rosi-2", "rosi-3"}) {
    const RobotSpec& robot = sc.robot(id);
    EXPECT_GE(robot.stations.size(), 6u) << id;
    EXPECT_LE(robot.stations.size(), 8u) << id;
  }
  const World world = load_scenario_world(sc);
  EXPECT_GE(world.spec().doors.size(), 4u);
  EXPECT_GE(world.spec().extinguishers.size(), 3u);
}

TEST(ShippedFiles, OfficeScanTime) {
  const Scenario sc = load_scenario(std::string(COMAP_SOURCE_ROOT) + "/sim/scenarios/office.yaml");
  const World world = load_scenario_world(sc);
  int scans = 0;
  std::size_t returns = 0;
  const auto start = std::chrono::steady_clock::now();
  for (const RobotSpec& robot : sc.robots)
    for (const Station& st : robot_stations(sc, robot)) {
      const auto image = simulate_scan(world, sc.rosi, st.T_world_robot * robot.T_robot_sensor,
                                       sc.scan_noise, st.scan_seed);
      for (const float r : image.ranges) returns += r > 0.0f;
      ++scans;
    }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      scans;
  std::cout << "[ timing ] office: " << scans << " scans, " << ms << " ms per scan, "
            << static_cast<double>(returns) / scans << " returns per scan\n";
  // Indoors nearly every beam returns.
  EXPECT_GT(static_cast<double>(returns) / scans, 0.9 * 48000);
  // Generous bound for loaded CI machines; the target on one idle core is < 15 ms.
  EXPECT_LT(ms, 150.0);
}

}  // namespace
}  // namespace comap::sim
