#include "scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "config/yaml_fields.h"

namespace comap::sim {
namespace scenario_test {

using config::ConfigError;
using ::testing::HasSubstr;

const std::string kScenario = R"(world: worlds/room.yaml
seed: 11
station_interval: 10.0
rosi: {max_range: 6.0, rows: 60}
scan_noise: {dropout: 0.01}
robots:
  - id: rosi-a
    mount: {xyz: [0.2, 0.0, 0.6]}
    stations:
      - {x: 1.0, y: 2.0, yaw_deg: 90}
      - {x: 3.0, y: 2.0, yaw_deg: 0}
  - id: rosi-b
    start_offset: 2.5
    mount: {xyz: [0.1, 0.0, 0.5], rpy_deg: [0, 0, 90]}
    stations:
      - {x: 5.0, y: 1.0, yaw_deg: 180}
)";

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "bad.yaml", "/base");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ParseScenario, ReadsRobotsModelAndNoise) {
  const Scenario sc = parse_scenario(kScenario, "sc.yaml", "/data/scenarios");
  EXPECT_EQ(sc.world_path, "/data/scenarios/worlds/room.yaml");
  EXPECT_EQ(sc.seed, 11u);
  EXPECT_DOUBLE_EQ(sc.rosi.max_range, 6.0);
  EXPECT_EQ(sc.rosi.rows, 60);
  EXPECT_EQ(sc.rosi.beams, 400);  // not overridden
  EXPECT_DOUBLE_EQ(sc.scan_noise.dropout, 0.01);
  EXPECT_DOUBLE_EQ(sc.pose_noise.translation_sigma, 0.0);
  ASSERT_EQ(sc.robots.size(), 2u);
  EXPECT_EQ(sc.robots[0].id, "rosi-a");
  EXPECT_TRUE(sc.robots[0].T_robot_sensor.translation().isApprox(Eigen::Vector3d(0.2, 0, 0.6)));
  EXPECT_TRUE(sc.robots[0].T_robot_sensor.linear().isIdentity());
  // rpy yaw 90: the sensor's x is the robot's y.
  EXPECT_TRUE((sc.robots[1].T_robot_sensor.linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(sc.robot("rosi-b").stations.size(), 1u);
  EXPECT_THROW(sc.robot("rosi-z"), std::out_of_range);
}

TEST(ParseScenario, StrictKeys) {
  std::string bad = kScenario;
  bad.replace(bad.find("yaw_deg: 0}"), 11, "yaw: 0}");
  const std::string error = error_of(bad);
  EXPECT_THAT(error, HasSubstr("bad.yaml:11:"));
  EXPECT_THAT(error, HasSubstr("missing required key 'yaw_deg'; is key 'yaw' a misspelling?"));
  EXPECT_THAT(error, HasSubstr("station #2 of rosi-a"));

  std::string unknown = kScenario;
  unknown.replace(unknown.find("yaw_deg: 0}"), 11, "yaw_deg: 0, z: 1}");
  EXPECT_THAT(error_of(unknown), HasSubstr("bad.yaml:11:"));
  EXPECT_THAT(error_of(unknown), HasSubstr("unknown key 'z'"));

  std::string missing = kScenario;
  missing.replace(missing.find("    mount: {xyz: [0.2, 0.0, 0.6]}\n"), 34, "");
  EXPECT_THAT(error_of(missing), HasSubstr("missing required key 'mount'"));

  std::string twice = kScenario;
  twice.replace(twice.find("id: rosi-b"), 10, "id: rosi-a");
  EXPECT_THAT(error_of(twice), HasSubstr("duplicate robot id 'rosi-a'"));

  EXPECT_THAT(error_of("world: w.yaml\nrobots: []\n"), HasSubstr("at least one robot"));
  EXPECT_THAT(error_of(kScenario + "extra: 1\n"),
              HasSubstr("bad.yaml:17:1: scenario: unknown key 'extra'"));
  EXPECT_THAT(error_of("world: w.yaml\nseed: -3\nrobots: []\n"), HasSubstr("non-negative integer"));
}

TEST(RobotStations, TruePosesStampsAndSeeds) {
  const Scenario sc = parse_scenario(kScenario, "sc.yaml", "/");
  const auto a = robot_stations(sc, "rosi-a");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_TRUE(a[0].T_world_robot.translation().isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_TRUE(
      (a[0].T_world_robot.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  // No pose noise: the estimate is the truth.
  EXPECT_TRUE(a[1].T_world_robot_estimate.isApprox(a[1].T_world_robot));
  EXPECT_EQ(a[0].stamp_offset.count(), 0);
  EXPECT_EQ(a[1].stamp_offset, std::chrono::seconds(10));
  EXPECT_NE(a[0].scan_seed, a[1].scan_seed);
  const auto b = robot_stations(sc, "rosi-b");
  EXPECT_EQ(b[0].stamp_offset, std::chrono::milliseconds(2500));
  EXPECT_NE(b[0].scan_seed, a[0].scan_seed);
  // Deterministic.
  EXPECT_EQ(robot_stations(sc, "rosi-a")[1].scan_seed, a[1].scan_seed);
}

TEST(RobotStations, PoseNoiseIsSeededAndOfTheRightSize) {
  std::string text = kScenario;
  text.replace(text.find("seed: 11\n"), 9,
               "seed: 11\npose_noise: {translation_sigma: 0.1, yaw_sigma_deg: 2}\n");
  Scenario sc = parse_scenario(text, "sc.yaml", "/");
  EXPECT_NEAR(sc.pose_noise.yaw_sigma, 2 * M_PI / 180, 1e-12);
  // Many stations to measure the spread.
  sc.robots[0].stations.assign(2000, StationSpec{1.0, 2.0, 0.0});
  const auto st = robot_stations(sc, sc.robots[0]);
  double sx = 0, syaw = 0;
  for (const Station& s : st) {
    const Eigen::Vector3d dt =
        s.T_world_robot_estimate.translation() - s.T_world_robot.translation();
    EXPECT_DOUBLE_EQ(dt.z(), 0.0);
    sx += dt.x() * dt.x();
    const Eigen::Matrix3d dR =
        s.T_world_robot.linear().transpose() * s.T_world_robot_estimate.linear();
    const double yaw = std::atan2(dR(1, 0), dR(0, 0));
    syaw += yaw * yaw;
  }
  EXPECT_NEAR(std::sqrt(sx / st.size()), 0.1, 0.01);
  EXPECT_NEAR(std::sqrt(syaw / st.size()), 2 * M_PI / 180, 0.003);
  const auto again = robot_stations(sc, sc.robots[0]);
  EXPECT_TRUE(again[5].T_world_robot_estimate.isApprox(st[5].T_world_robot_estimate));
}

TEST(ParseScenario, OdometryIsNoneOrStrictOptions) {
  const auto with = [](const std::string& line) {
    std::string text = kScenario;
    text.replace(text.find("seed: 11\n"), 9, "seed: 11\n" + line + "\n");
    return text;
  };
  EXPECT_FALSE(parse_scenario(kScenario, "sc.yaml", "/").odometry.has_value());
  EXPECT_FALSE(parse_scenario(with("odometry: none"), "sc.yaml", "/").odometry.has_value());
  const Scenario sc = parse_scenario(
      with("odometry: {translation_per_m: 0.05, yaw_deg_per_10m: 2, yaw_deg_per_90deg: 0.5}"),
      "sc.yaml", "/");
  ASSERT_TRUE(sc.odometry.has_value());
  EXPECT_DOUBLE_EQ(sc.odometry->translation_per_m, 0.05);
  EXPECT_DOUBLE_EQ(sc.odometry->yaw_deg_per_10m, 2.0);
  EXPECT_DOUBLE_EQ(sc.odometry->yaw_deg_per_90deg, 0.5);
  EXPECT_EQ(sc.odometry->seed, 11u);  // the scenario's seed unless given
  const Scenario defaults = parse_scenario(with("odometry: {seed: 5}"), "sc.yaml", "/");
  ASSERT_TRUE(defaults.odometry.has_value());
  EXPECT_DOUBLE_EQ(defaults.odometry->translation_per_m, 0.02);
  EXPECT_EQ(defaults.odometry->seed, 5u);
  EXPECT_THAT(error_of(with("odometry: {translation_per_m: 0.02, drift: 1}")), HasSubstr("drift"));
  EXPECT_THAT(error_of(with("odometry: {translation_per_m: -0.02}")),
              HasSubstr("translation_per_m"));
  EXPECT_THAT(error_of(with("odometry: lots")), HasSubstr("bad.yaml:3"));
  EXPECT_THAT(error_of(with("odometry: lots")), HasSubstr("'none' or a mapping"));
}

TEST(RobotStations, OdometryDriftsFromTheTrueStartAndCarriesItsCovariance) {
  std::string text = kScenario;
  text.replace(text.find("seed: 11\n"), 9, "seed: 11\nodometry: {seed: 3}\n");
  Scenario sc = parse_scenario(text, "sc.yaml", "/");
  sc.robots[0].stations = {{1, 2, 0}, {9, 2, 0}, {9, 8, M_PI / 2}, {1, 8, M_PI}};
  const auto st = robot_stations(sc, sc.robots[0]);
  ASSERT_EQ(st.size(), 4u);
  EXPECT_TRUE(st[0].T_world_robot_estimate.isApprox(st[0].T_world_robot));
  double previous = -1.0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(st[i].pose_covariance.has_value());
    const double trace = st[i].pose_covariance->trace();
    EXPECT_GT(trace, previous);
    previous = trace;
    EXPECT_EQ(st[i].T_world_robot_estimate.translation().z(), 0.0);
  }
  EXPECT_GT((st[3].T_world_robot_estimate.translation() - st[3].T_world_robot.translation()).norm(),
            1e-4);
  // The truth does not move; without odometry there is no covariance to send.
  sc.odometry.reset();
  const auto exact = robot_stations(sc, sc.robots[0]);
  EXPECT_TRUE(exact[3].T_world_robot.isApprox(st[3].T_world_robot));
  EXPECT_TRUE(exact[3].T_world_robot_estimate.isApprox(exact[3].T_world_robot));
  EXPECT_FALSE(exact[3].pose_covariance.has_value());
}

}  // namespace scenario_test
}  // namespace comap::sim
