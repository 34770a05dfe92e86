#pragma once
// A simulation scenario: which world, the RoSi model, and per robot its sensor mount and the
// scan stations it visits. Loaded from YAML with strict keys (errors name file:line:col).
//
//   world: ../worlds/office.yaml        # relative to the scenario file
//   seed: 7
//   station_interval: 15.0              # seconds between consecutive stations (optional)
//   rosi: {max_range: 8.0}              # optional RosiModel overrides
//   scan_noise: {dropout: 0.002}        # optional ScanNoise overrides
//   pose_noise: {translation_sigma: 0.0, yaw_sigma_deg: 0.0}   # optional, default exact
//   odometry: none                      # optional, default none: the estimate is the truth
//   odometry: {translation_per_m: 0.02, yaw_deg_per_10m: 1.0, yaw_deg_per_90deg: 1.0, seed: 3}
//                                       # drifting wheel odometry (wheel_odometry.h); every key
//                                       # optional (these defaults; seed: the scenario's)
//   robots:
//     - id: rosi-1
//       start_offset: 0.0               # optional, seconds
//       mount: {xyz: [0.2, 0.0, 0.6], rpy_deg: [0, 0, 0]}      # T_robot_sensor
//       stations:
//         - {x: 2.0, y: 5.0, yaw_deg: 0}
#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "range/range_image.h"
#include "rosi_simulator.h"
#include "wheel_odometry.h"
#include "world.h"

namespace comap::sim {

// Noise of the logged pose estimate against the true station pose (default: none).
struct PoseNoise {
  double translation_sigma = 0.0;  // metres, per horizontal axis
  double yaw_sigma = 0.0;          // rad
};

// A scan station in the world frame: the robot stands at (x, y) on the floor facing yaw.
struct StationSpec {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

struct RobotSpec {
  std::string id;
  Eigen::Isometry3d T_robot_sensor = Eigen::Isometry3d::Identity();
  double start_offset = 0.0;  // seconds after the scenario start of the first station
  std::vector<StationSpec> stations;
};

struct Scenario {
  std::string source;      // the file it came from (or the name given to parse_scenario)
  std::string world_path;  // resolved against the scenario file's folder
  std::uint64_t seed = 1;
  double station_interval = 15.0;  // seconds; a half-turn scan itself takes 6 s
  range::RosiModel rosi;
  ScanNoise scan_noise;
  PoseNoise pose_noise;
  // Drifting odometry between the stations; none: the estimate is the true station pose.
  std::optional<WheelOdometryOptions> odometry;
  std::vector<RobotSpec> robots;

  // Throws std::out_of_range for an unknown id.
  const RobotSpec& robot(std::string_view id) const;
};

// One visit of one robot: where it truly is, what its pose estimate says, when it scans
// (offset from the scenario start) and the seed of that scan's simulation.
//
// The estimate: with odometry, the wheel odometry's pose at the station (driven from the
// true first station); else the true pose. pose_noise then adds independent noise per
// station (translation_sigma on x and y, yaw_sigma on yaw). The covariance: with odometry,
// the odometry's (wheel_odometry.h) plus pose_noise's variances; else none (the scan keeps
// the default of scan::ScanRecord).
struct Station {
  int index = 0;
  Eigen::Isometry3d T_world_robot = Eigen::Isometry3d::Identity();           // truth
  Eigen::Isometry3d T_world_robot_estimate = Eigen::Isometry3d::Identity();  // logged
  std::optional<geometry::Matrix6d> pose_covariance;                         // logged
  std::chrono::nanoseconds stamp_offset{0};
  std::uint64_t scan_seed = 0;
};

// The stations of a robot in path order; deterministic from the scenario seed and robot id.
std::vector<Station> robot_stations(const Scenario& scenario, const RobotSpec& robot);
std::vector<Station> robot_stations(const Scenario& scenario, std::string_view robot_id);

// Throws ConfigError (common/config/yaml_fields.h). `base_dir` resolves a relative world path.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::string& base_dir);
Scenario load_scenario(const std::string& path);
// The scenario's world, loaded from world_path.
World load_scenario_world(const Scenario& scenario);

}  // namespace comap::sim
