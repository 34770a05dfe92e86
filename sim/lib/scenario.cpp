#include "scenario.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "config/yaml_fields.h"
#include "geometry/angles.h"
#include "geometry/pose.h"
#include "random.h"
#include "world_reader.h"

namespace comap::sim {

using config::ConfigError;
using config::Fields;
using config::parse_yaml;
using config::read_text_file;
using config::sequence;
using config::where;

namespace {

using geometry::kDeg;

void parse_rosi(Fields& top, range::RosiModel& m) {
  const YAML::Node node = top.optional_node("rosi");
  if (!node) return;
  Fields f(node, top.source(), "rosi");
  m.beams = f.integer("beams", m.beams);
  m.fan_degrees = f.positive_or("fan_degrees", m.fan_degrees);
  m.rows = f.integer("rows", m.rows);
  m.rotation_degrees = f.positive_or("rotation_degrees", m.rotation_degrees);
  m.max_range = f.positive_or("max_range", m.max_range);
  m.range_noise = f.positive_or("range_noise", m.range_noise, true);
  m.range_resolution = f.positive_or("range_resolution", m.range_resolution);
  if (m.beams < 1) f.fail_key("beams", "key 'beams' must be >= 1");
  if (m.rows < 1) f.fail_key("rows", "key 'rows' must be >= 1");
  if (m.fan_degrees >= 180.0) f.fail_key("fan_degrees", "key 'fan_degrees' must be < 180");
  if (m.rotation_degrees > 360.0)
    f.fail_key("rotation_degrees", "key 'rotation_degrees' must be <= 360");
  f.finish();
}

void parse_scan_noise(Fields& top, ScanNoise& n) {
  const YAML::Node node = top.optional_node("scan_noise");
  if (!node) return;
  Fields f(node, top.source(), "scan_noise");
  const auto probability = [&](const char* key, double fallback) {
    const double p = f.positive_or(key, fallback, true);
    if (p > 1.0) f.fail_key(key, std::string("key '") + key + "' must be within 0..1");
    return p;
  };
  n.range_quantum = f.positive_or("range_quantum", n.range_quantum, true);
  n.dropout = probability("dropout", n.dropout);
  n.grazing_dropout = probability("grazing_dropout", n.grazing_dropout);
  n.grazing_start_deg = f.positive_or("grazing_start_deg", n.grazing_start_deg, true);
  if (n.grazing_start_deg >= 90.0)
    f.fail_key("grazing_start_deg", "key 'grazing_start_deg' must be < 90");
  n.dark_dropout = probability("dark_dropout", n.dark_dropout);
  n.dark_reflectivity = probability("dark_reflectivity", n.dark_reflectivity);
  n.intensity_sigma = f.positive_or("intensity_sigma", n.intensity_sigma, true);
  f.finish();
}

Eigen::Isometry3d parse_mount(Fields& robot) {
  Fields f(robot.node("mount"), robot.source(), "mount");
  const Eigen::Vector3d xyz = f.vec3("xyz");
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (f.has("rpy_deg")) rpy = f.vec3("rpy_deg") * kDeg;
  f.finish();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = xyz;
  return T;
}

// `odometry: none` or a mapping of WheelOdometryOptions (absent: none).
void parse_odometry(Fields& top, Scenario& sc) {
  const YAML::Node node = top.optional_node("odometry");
  if (!node) return;
  if (node.IsScalar() && node.Scalar() == "none") return;
  if (!node.IsMap())
    top.fail(node,
             "key 'odometry' must be 'none' or a mapping (translation_per_m, "
             "yaw_deg_per_10m, yaw_deg_per_90deg, seed)");
  Fields f(node, top.source(), "odometry");
  WheelOdometryOptions o;
  o.translation_per_m = f.positive_or("translation_per_m", o.translation_per_m, true);
  o.yaw_deg_per_10m = f.positive_or("yaw_deg_per_10m", o.yaw_deg_per_10m, true);
  o.yaw_deg_per_90deg = f.positive_or("yaw_deg_per_90deg", o.yaw_deg_per_90deg, true);
  o.seed = f.unsigned_integer("seed", sc.seed);
  f.finish();
  sc.odometry = o;
}

}  // namespace

const RobotSpec& Scenario::robot(std::string_view id) const {
  for (const RobotSpec& r : robots)
    if (r.id == id) return r;
  throw std::out_of_range("scenario " + source + ": no robot '" + std::string(id) + "'");
}

std::vector<Station> robot_stations(const Scenario& scenario, const RobotSpec& robot) {
  const std::uint64_t robot_seed = derive_seed(scenario.seed, stable_hash(robot.id));
  std::vector<PlanarPose> path;
  for (const StationSpec& s : robot.stations) path.push_back({s.x, s.y, s.yaw});
  std::vector<OdometryPose> odometry;
  if (scenario.odometry)
    odometry = integrate_wheel_odometry(
        path, *scenario.odometry, derive_seed(scenario.odometry->seed, stable_hash(robot.id)));
  const PoseNoise& noise = scenario.pose_noise;
  std::vector<Station> out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PlanarPose& truth = path[i];
    const PlanarPose estimate = odometry.empty() ? truth : odometry[i].pose;
    Station st;
    st.index = static_cast<int>(i);
    st.T_world_robot = geometry::planar_pose(truth.x, truth.y, 0.0, truth.yaw);
    Rng rng(derive_seed(robot_seed, 2 * i));
    const double dx = noise.translation_sigma * rng.normal();
    const double dy = noise.translation_sigma * rng.normal();
    const double dyaw = noise.yaw_sigma * rng.normal();
    st.T_world_robot_estimate =
        geometry::planar_pose(estimate.x + dx, estimate.y + dy, 0.0, estimate.yaw + dyaw);
    if (!odometry.empty()) {
      geometry::Matrix6d C = pose_covariance(odometry[i].covariance, *scenario.odometry);
      C(0, 0) += noise.translation_sigma * noise.translation_sigma;
      C(1, 1) += noise.translation_sigma * noise.translation_sigma;
      C(5, 5) += noise.yaw_sigma * noise.yaw_sigma;
      st.pose_covariance = C;
    }
    const double t = robot.start_offset + scenario.station_interval * static_cast<double>(i);
    st.stamp_offset = std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(t * 1e9)));
    st.scan_seed = derive_seed(robot_seed, 2 * i + 1);
    out.push_back(st);
  }
  return out;
}

std::vector<Station> robot_stations(const Scenario& scenario, std::string_view robot_id) {
  return robot_stations(scenario, scenario.robot(robot_id));
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::string& base_dir) {
  const YAML::Node root = parse_yaml(yaml_text, source);
  Fields top(root, source, "scenario");
  Scenario sc;
  sc.source = source;
  const std::filesystem::path world(top.text("world"));
  sc.world_path = (world.is_absolute() ? world : std::filesystem::path(base_dir) / world)
                      .lexically_normal()
                      .string();
  sc.seed = top.unsigned_integer("seed", sc.seed);
  sc.station_interval = top.positive_or("station_interval", sc.station_interval);
  parse_rosi(top, sc.rosi);
  parse_scan_noise(top, sc.scan_noise);
  if (const YAML::Node node = top.optional_node("pose_noise")) {
    Fields f(node, source, "pose_noise");
    sc.pose_noise.translation_sigma = f.positive_or("translation_sigma", 0.0, true);
    sc.pose_noise.yaw_sigma = f.positive_or("yaw_sigma_deg", 0.0, true) * kDeg;
    f.finish();
  }
  parse_odometry(top, sc);

  std::set<std::string> ids;
  const auto robots = sequence(top.node("robots"), source, "robots");
  if (robots.empty()) top.fail_key("robots", "key 'robots' must list at least one robot");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    Fields f(robots[i], source, "robot #" + std::to_string(i + 1));
    RobotSpec r;
    r.id = f.text("id");
    if (!ids.insert(r.id).second) f.fail_key("id", "duplicate robot id '" + r.id + "'");
    r.start_offset = f.positive_or("start_offset", 0.0, true);
    r.T_robot_sensor = parse_mount(f);
    const auto stations = sequence(f.node("stations"), source, "stations of " + r.id);
    if (stations.empty()) f.fail_key("stations", "robot '" + r.id + "' has no stations");
    for (std::size_t k = 0; k < stations.size(); ++k) {
      Fields sf(stations[k], source, "station #" + std::to_string(k + 1) + " of " + r.id);
      StationSpec s;
      s.x = sf.number("x");
      s.y = sf.number("y");
      s.yaw = sf.number("yaw_deg") * kDeg;
      sf.finish();
      r.stations.push_back(s);
    }
    f.finish();
    sc.robots.push_back(std::move(r));
  }
  top.finish();
  return sc;
}

Scenario load_scenario(const std::string& path) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return parse_scenario(read_text_file(path), path, base.empty() ? "." : base);
}

World load_scenario_world(const Scenario& scenario) { return load_world(scenario.world_path); }

}  // namespace comap::sim
