#include "dds/robot_partition.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "common/dds/test_scans.h"
#include "dds/endpoints.h"
#include "dds/scan_convert.h"

namespace comap::dds {
namespace robot_partition_test {

using Kind = WriterScope::Kind;

TEST(RobotPartition, TheDefaultPartitionSpeaksForAnyRobot) {
  for (const auto& partitions : {std::vector<std::string>{}, std::vector<std::string>{""}}) {
    const WriterScope s = scope_of_partitions(partitions);
    EXPECT_EQ(s.kind, Kind::any_robot);
    EXPECT_TRUE(s.may_speak_for("rosi-1"));
    EXPECT_TRUE(s.may_speak_for("anyone"));
  }
}

TEST(RobotPartition, ARobotPartitionSpeaksOnlyForItsRobot) {
  EXPECT_EQ(robot_partition("rosi-1"), "robot.rosi-1");
  const WriterScope s = scope_of_partitions({"robot.rosi-1"});
  EXPECT_EQ(s.kind, Kind::one_robot);
  EXPECT_EQ(s.robot_id, "rosi-1");
  EXPECT_TRUE(s.may_speak_for("rosi-1"));
  EXPECT_FALSE(s.may_speak_for("rosi-2"));
  EXPECT_FALSE(s.may_speak_for("rosi-1x"));
  EXPECT_FALSE(s.may_speak_for(""));
}

TEST(RobotPartition, AnythingElseSpeaksForNobody) {
  for (const auto& partitions : std::vector<std::vector<std::string>>{
           {"robot.rosi-1", "robot.rosi-2"},  // two robots at once
           {"", "robot.rosi-1"},              // the default one and a robot's
           {"robot.*"},                       // a wildcard
           {"robot.rosi-?"},
           {"robot."},
           {"fleet.rosi-1"}}) {
    const WriterScope s = scope_of_partitions(partitions);
    EXPECT_EQ(s.kind, Kind::none) << partitions.front();
    EXPECT_FALSE(s.may_speak_for("rosi-1"));
  }
}

// Over a real domain: a reader in the default and the robot partitions sees both writers and
// tells their scopes apart by the partition each offered.
TEST(RobotPartition, AReaderTellsEachWritersScope) {
  const dds_domainid_t domain = static_cast<dds_domainid_t>(100 + (getpid() * 7 + 5) % 120);
  Participant p({domain, COMAP_SOURCE_ROOT "/deployments/cyclone/loopback.xml"});
  Reader<comap_msg_Scan> reader(p, in_default_and_robot_partitions(scan_qos()));
  Writer<comap_msg_Scan> robot(p, in_partition(scan_qos(), robot_partition("rosi-1")));
  Writer<comap_msg_Scan> plain(p, scan_qos());
  Writer<comap_msg_Scan> other(p, in_partition(scan_qos(), "elsewhere"));
  WireScan a(testing_support::make_test_scan(1));
  robot.write(a.msg());
  plain.write(a.msg());
  other.write(a.msg());
  WriterScopes scopes(reader.get());
  std::vector<Kind> kinds;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (kinds.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    reader.take_each([&](const comap_msg_Scan&, const dds_sample_info_t& info) {
      kinds.push_back(scopes.of(info.publication_handle).kind);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::sort(kinds.begin(), kinds.end());
  EXPECT_EQ(kinds, (std::vector<Kind>{Kind::any_robot, Kind::one_robot}));
  EXPECT_EQ(other.matched_readers(), 0u);  // "elsewhere" is not read
}

// A writer that left before its samples were taken is judged by the partition it had.
TEST(RobotPartition, AWriterThatLeftKeepsItsScope) {
  const dds_domainid_t domain = static_cast<dds_domainid_t>(100 + (getpid() * 7 + 6) % 120);
  Participant p({domain, COMAP_SOURCE_ROOT "/deployments/cyclone/loopback.xml"});
  Reader<comap_msg_Scan> reader(p, in_default_and_robot_partitions(scan_qos()));
  WriterScopes scopes(reader.get());
  {
    Writer<comap_msg_Scan> robot(p, in_partition(scan_qos(), robot_partition("rosi-1")));
    robot.write(WireScan(testing_support::make_test_scan(1)).msg());
  }
  std::vector<WriterScope> seen;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (seen.empty() && std::chrono::steady_clock::now() < deadline) {
    reader.take_each([&](const comap_msg_Scan&, const dds_sample_info_t& info) {
      seen.push_back(scopes.of(info.publication_handle));
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].kind, Kind::one_robot);
  EXPECT_EQ(seen[0].robot_id, "rosi-1");
}

}  // namespace robot_partition_test
}  // namespace comap::dds
