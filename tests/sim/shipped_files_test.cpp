// Every shipped config loads with its loader (and no shipped config is one that nothing
// loads), and the office scenario is what the demo needs.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "feature_model.h"
#include "fleet_config.h"
#include "geometry/pose.h"
#include "landmarks/landmark_knowledge_io.h"
#include "map_eval.h"
#include "rosi_simulator.h"
#include "scenario.h"
#include "world.h"
#include "world_reader.h"

namespace comap::sim {
namespace shipped_files_test {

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

// Which loader reads the configs of which folder (relative to the repository, searched
// recursively): every shipped .yaml/.yml must be claimed by one of them, so a config that no
// test ever loads cannot ship (in the manner of Cartographer's configuration_files_test,
// which loads every shipped configuration).
struct ConfigLoader {
  const char* folder;
  const char* what;
  std::function<void(const std::string& path)> load;
};

const std::vector<ConfigLoader>& config_loaders() {
  static const std::vector<ConfigLoader> loaders = {
      {"sim/worlds", "world (sim::load_world)", [](const std::string& path) { load_world(path); }},
      {"sim/scenarios", "scenario (sim::load_scenario, with its world)",
       [](const std::string& path) { load_scenario_world(load_scenario(path)); }},
      {"slave/models", "feature models (slave::load_feature_models)",
       [](const std::string& path) {
         if (slave::load_feature_models(path).empty()) throw std::runtime_error("no models");
       }},
      {"master/models", "landmark knowledge (master::landmarks::load_knowledge)",
       [](const std::string& path) { master::landmarks::load_knowledge(path); }},
      {"deployments/fleets", "fleet (master::load_fleet_config)",
       [](const std::string& path) {
         if (master::load_fleet_config(path).robots.empty()) throw std::runtime_error("no robots");
       }},
  };
  return loaders;
}

bool is_yaml(const fs::path& path) {
  return path.extension() == ".yaml" || path.extension() == ".yml";
}

// Every .yaml/.yml of the repository, relative to it and sorted, outside what is not shipped:
// build trees (build*/ at the top), out/ (ignored by .gitignore like build/), tests/,
// node_modules/ and .git/.
std::vector<std::string> shipped_yaml_files() {
  const fs::path root = fs::path(COMAP_SOURCE_ROOT);
  std::vector<std::string> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory()) {
      const bool top = it.depth() == 0;
      if (name == ".git" || name == "node_modules" ||
          (top && (name == "tests" || name == "out" || name.rfind("build", 0) == 0)))
        it.disable_recursion_pending();
      continue;
    }
    if (is_yaml(it->path())) out.push_back(fs::relative(it->path(), root).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const ConfigLoader* loader_for(const std::string& relative) {
  for (const ConfigLoader& loader : config_loaders()) {
    const std::string prefix = std::string(loader.folder) + "/";
    if (relative.rfind(prefix, 0) == 0) return &loader;
  }
  return nullptr;
}

TEST(ShippedFiles, EveryShippedConfigLoadsWithItsLoader) {
  const auto files = shipped_yaml_files();
  std::set<std::string> folders_used;
  for (const std::string& relative : files) {
    SCOPED_TRACE(relative);
    const ConfigLoader* loader = loader_for(relative);
    if (!loader) {
      ADD_FAILURE() << relative
                    << ": a shipped YAML file that no loader claims. Load it in "
                       "tests/sim/shipped_files_test.cpp (config_loaders) or do not ship it.";
      continue;
    }
    folders_used.insert(loader->folder);
    try {
      loader->load((fs::path(COMAP_SOURCE_ROOT) / relative).string());
    } catch (const std::exception& e) {
      ADD_FAILURE() << relative << " does not load as a " << loader->what << ": " << e.what();
    }
  }
  // Each loader still finds its files: a moved folder must move here too.
  for (const ConfigLoader& loader : config_loaders())
    EXPECT_TRUE(folders_used.count(loader.folder))
        << "no shipped config under " << loader.folder << " (" << loader.what << ")";
}

TEST(ShippedFiles, TheWalkFindsTheShippedConfigsAndSkipsWhatIsNotShipped) {
  const auto files = shipped_yaml_files();
  for (const char* shipped : {"sim/worlds/office.yaml", "deployments/fleets/office.yaml",
                              "master/models/landmarks.yaml", "slave/models/features.yaml"})
    EXPECT_NE(std::find(files.begin(), files.end(), shipped), files.end()) << shipped;
  for (const std::string& f : files) {
    EXPECT_NE(f.rfind("tests/", 0), 0u) << f;
    EXPECT_NE(f.rfind("build", 0), 0u) << f;
  }
  EXPECT_EQ(loader_for("deployments/cyclone/extra.yaml"), nullptr);
  EXPECT_EQ(loader_for("README.yaml"), nullptr);
  ASSERT_NE(loader_for("deployments/fleets/site/a.yml"), nullptr);
  EXPECT_STREQ(loader_for("deployments/fleets/site/a.yml")->folder, "deployments/fleets");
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

// Indoors most beams return (losses: grazing floor and ceiling, beyond 8 m, dark crate). The
// time per scan is measured by comap-bench (BM_SimulateOfficeScan), not here.
TEST(ShippedFiles, OfficeScansReturnMostBeams) {
  const Scenario sc = load_scenario(std::string(COMAP_SOURCE_ROOT) + "/sim/scenarios/office.yaml");
  const World world = load_scenario_world(sc);
  int scans = 0;
  std::size_t returns = 0;
  for (const RobotSpec& robot : sc.robots)
    for (const Station& st : robot_stations(sc, robot)) {
      const auto image = simulate_scan(world, sc.rosi, st.T_world_robot * robot.T_robot_sensor,
                                       sc.scan_noise, st.scan_seed);
      for (const float r : image.ranges) returns += r > 0.0f;
      ++scans;
    }
  EXPECT_GT(static_cast<double>(returns) / scans, 0.8 * 48000);
}

}  // namespace shipped_files_test
}  // namespace comap::sim

namespace comap::sim {
namespace shipped_files_test {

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

}  // namespace shipped_files_test
}  // namespace comap::sim
