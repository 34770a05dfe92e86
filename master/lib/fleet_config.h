#pragma once
// The fleet a master serves: which robots may send scans, and the master's own options.
// Typed options loaded from YAML with the strict reader (common/config/yaml_fields.h):
// unknown or missing keys and bad values are config::ConfigErrors naming file:line:col.
#include <string>
#include <vector>

namespace comap::master {

struct RobotEntry {
  std::string id;
  std::string sensor = "rosi";  // the only sensor kind so far
  std::string log;              // replay log for this robot, relative to the config file
};

struct FleetConfig {
  std::string name;
  std::vector<RobotEntry> robots;
  double range_noise = 0.005;  // metres, 1 sigma: sets the voxel size
};

FleetConfig parse_fleet_config(const std::string& yaml_text, const std::string& source_name);
FleetConfig load_fleet_config(const std::string& path);

}  // namespace comap::master
