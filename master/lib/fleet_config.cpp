#include "fleet_config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace comap::master {

namespace {

[[noreturn]] void fail(const std::string& source, const YAML::Node& node, const std::string& what) {
  throw std::runtime_error(source + ":" + std::to_string(node.Mark().line + 1) + ": " + what);
}

void require_only(const std::string& source, const YAML::Node& node,
                  const std::set<std::string>& allowed, const std::string& where) {
  if (!node.IsMap()) fail(source, node, where + " must be a mapping");
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (!allowed.count(key)) fail(source, kv.first, "unknown key '" + key + "' in " + where);
  }
}

}  // namespace

FleetConfig parse_fleet_config(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source_name + ": " + e.what());
  }
  require_only(source_name, root, {"fleet", "range_noise", "robots"}, "the fleet config");
  FleetConfig config;
  try {
    if (!root["fleet"]) fail(source_name, root, "missing key 'fleet'");
    config.name = root["fleet"].as<std::string>();
    if (root["range_noise"]) config.range_noise = root["range_noise"].as<double>();
    if (!(config.range_noise > 0))
      fail(source_name, root["range_noise"], "range_noise must be > 0");
    if (!root["robots"] || !root["robots"].IsSequence())
      fail(source_name, root, "missing list 'robots'");
    std::set<std::string> seen;
    for (const auto& node : root["robots"]) {
      require_only(source_name, node, {"id", "sensor", "log"}, "a robot entry");
      if (!node["id"]) fail(source_name, node, "a robot entry needs an 'id'");
      RobotEntry robot;
      robot.id = node["id"].as<std::string>();
      if (node["sensor"]) robot.sensor = node["sensor"].as<std::string>();
      if (robot.sensor != "rosi")
        fail(source_name, node["sensor"], "unknown sensor '" + robot.sensor + "' (known: rosi)");
      if (node["log"]) robot.log = node["log"].as<std::string>();
      if (!seen.insert(robot.id).second)
        fail(source_name, node["id"], "robot id '" + robot.id + "' appears twice");
      config.robots.push_back(robot);
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return config;
}

FleetConfig load_fleet_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read fleet config '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse_fleet_config(text.str(), path);
}

}  // namespace comap::master
