#include "fleet_config.h"

#include <gtest/gtest.h>

namespace comap::master {
namespace fleet_config_test {

TEST(FleetConfig, ParsesRobotsAndRangeNoise) {
  const auto c = parse_fleet_config(
      "fleet: lab\nrange_noise: 0.01\nrobots:\n  - id: a\n  - id: b\n    log: b.mcap\n", "f.yaml");
  EXPECT_EQ(c.name, "lab");
  EXPECT_DOUBLE_EQ(c.range_noise, 0.01);
  ASSERT_EQ(c.robots.size(), 2u);
  EXPECT_EQ(c.robots[1].log, "b.mcap");
}

void expect_error(const std::string& yaml, const std::string& fragment) {
  try {
    parse_fleet_config(yaml, "fleet.yaml");
    FAIL() << "accepted: " << yaml;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fleet.yaml"), std::string::npos) << e.what();
  }
}

TEST(FleetConfig, RejectsUnknownKeysDuplicatesAndBadValues) {
  expect_error("fleet: x\nrobots: []\nspeed: 3\n", "unknown key 'speed'");
  expect_error("fleet: x\nrobots:\n  - id: a\n    colour: red\n", "fleet.yaml:4");
  expect_error("fleet: x\nrobots:\n  - id: a\n  - id: a\n", "appears twice");
  expect_error("fleet: x\nrobots:\n  - id: a\n    sensor: sonar\n", "unknown sensor");
  expect_error("fleet: x\nrange_noise: -1\nrobots: []\n", "range_noise");
  expect_error("robots: []\n", "missing required key 'fleet'");
  expect_error("fleet: x\n", "robots");
  expect_error("fleet: [unclosed\n", "fleet.yaml");
}

TEST(FleetConfig, RejectsARobotIdTheMasterWouldReject) {
  expect_error("fleet: x\nrobots:\n  - id: a\n  - id: slave 2\n", "fleet.yaml:4");
  expect_error("fleet: x\nrobots:\n  - id: \"slave\\n2\"\n", "not a well-formed robot id");
  expect_error("fleet: x\nrobots:\n  - id: " + std::string(65, 'r') + "\n",
               "not a well-formed robot id");
  expect_error("fleet: x\nrobots:\n  - id: \"\"\n", "fleet.yaml:3");
  EXPECT_EQ(parse_fleet_config("fleet: x\nrobots:\n  - id: R2-D2.v3_a\n", "f.yaml").robots[0].id,
            "R2-D2.v3_a");
}

TEST(FleetConfig, ShippedConfigsLoad) {
  const auto c = load_fleet_config(COMAP_SOURCE_ROOT "/deployments/fleets/office.yaml");
  EXPECT_EQ(c.robots.size(), 3u);
}

}  // namespace fleet_config_test
}  // namespace comap::master
