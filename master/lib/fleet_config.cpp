#include "fleet_config.h"

#include <set>

#include "config/yaml_fields.h"
#include "scan/robot_id.h"
#include "text/printable.h"

namespace comap::master {

FleetConfig parse_fleet_config(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = config::parse_yaml(yaml_text, source_name);
  config::Fields top(root, source_name, "fleet config");
  FleetConfig fleet;
  fleet.name = top.text("fleet");
  fleet.range_noise = top.positive_or("range_noise", fleet.range_noise);
  std::set<std::string> seen;
  for (const YAML::Node& node : config::sequence(top.node("robots"), source_name, "robots")) {
    config::Fields f(node, source_name, "robot entry");
    RobotEntry robot;
    robot.id = f.text("id");
    // The same rule the master's validator applies to every scan: a fleet naming a robot the
    // master would reject is a config error, not a robot whose scans are all refused.
    if (!scan::is_well_formed_robot_id(robot.id))
      f.fail_key("id", "robot id '" + text::escape_for_display(robot.id) +
                           "' is not a well-formed robot id (1.." +
                           std::to_string(scan::kMaxRobotIdLength) + " of [A-Za-z0-9_.-])");
    robot.sensor = f.text("sensor", robot.sensor);
    if (robot.sensor != "rosi")
      f.fail_key("sensor", "unknown sensor '" + robot.sensor + "' (known: rosi)");
    robot.log = f.text("log", robot.log);
    if (!seen.insert(robot.id).second)
      f.fail_key("id", "robot id '" + robot.id + "' appears twice");
    f.finish();
    fleet.robots.push_back(robot);
  }
  top.finish();
  return fleet;
}

FleetConfig load_fleet_config(const std::string& path) {
  return parse_fleet_config(config::read_text_file(path), path);
}

}  // namespace comap::master
