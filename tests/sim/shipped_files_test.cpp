// Every shipped world and scenario loads, and the office scenario is what the demo needs.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "geometry/pose.h"
#include "map_eval.h"
#include "rosi_simulator.h"
#include "scenario.h"
#include "world.h"
#include "world_reader.h"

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
  // Indoors most beams return (losses: grazing floor and ceiling, beyond 8 m, dark crate).
  EXPECT_GT(static_cast<double>(returns) / scans, 0.8 * 48000);
  // Generous bound for loaded CI machines; the target on one idle core is < 15 ms.
  EXPECT_LT(ms, 150.0);
}

}  // namespace
}  // namespace comap::sim

namespace comap::sim {
namespace {

TEST(ShippedFiles, OfficeScenarioCoversTheFloor) {
  const Scenario sc = load_scenario(std::string(COMAP_SOURCE_ROOT) + "/sim/scenarios/office.yaml");
  const World world = load_scenario_world(sc);
  std::vector<Eigen::Vector3f> map;
  std::vector<Eigen::Isometry3d> sensors;
  for (const RobotSpec& robot : sc.robots)
    for (const Station& st : robot_stations(sc, robot)) {
      const Eigen::Isometry3d T = st.T_world_robot * robot.T_robot_sensor;
      sensors.push_back(T);
      const auto image = simulate_scan(world, sc.rosi, T, sc.scan_noise, st.scan_seed);
      for (const auto& p : range::to_points(image)) map.push_back(T.cast<float>() * p);
    }
  const auto start = std::chrono::steady_clock::now();
  const MapQuality q = evaluate_map(map, world, sensors, sc.rosi);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ office ] " << q.num_map_points << " points, rms " << q.rms * 1000 << " mm, p95 "
            << q.p95 * 1000 << " mm, samples " << q.num_samples << ", visible " << q.num_visible
            << ", completeness visible " << q.completeness_visible << ", world "
            << q.completeness_world << ", eval " << s << " s\n";
  // The 22 forward-looking cones see about two thirds of all surfaces (not what lies behind
  // or right below a station, nor the gaps behind furniture); the simulated scans cover
  // nearly all of what they see within 5 cm, at the sensor's accuracy.
  EXPECT_GT(q.completeness_world, 0.6);
  EXPECT_GT(q.completeness_visible, 0.9);
  EXPECT_LT(q.rms, 0.005);
  EXPECT_LT(q.p95, 0.01);
}

}  // namespace
}  // namespace comap::sim
