// Bad scans sent over DDS to a real master: each is rejected with its reason, counted in
// stats, acknowledged as rejected; the master keeps running and loses nothing stored.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dds/endpoints.h"
#include "dds/scan_convert.h"
#include "dds/waitset.h"
#include "geometry/pose.h"
#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace rejection_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::seconds;

scan::ScanRecord valid_scan(std::uint32_t seq) {
  range::RosiModel model;
  model.rows = 12;
  model.beams = 40;
  scan::ScanRecord record;
  record.robot_id = "rosi-1";
  record.seq = seq;
  record.stamp = comap::now();
  record.T_world_robot = geometry::planar_pose(1, 1, 0, 0.1);
  record.image = model.empty_image();
  record.image.ranges.assign(record.image.size(), 3.0f);
  return record;
}

json stats(const ReservedDomain& domain, const std::string& log) {
  std::vector<std::string> argv = {bin("comap-query")};
  for (const auto& f : settled_flags()) argv.push_back(f);
  for (const auto& f : domain.flags()) argv.push_back(f);
  argv.push_back("stats");
  const auto [rc, out] = run(argv, log, kSettledRunTimeout);
  EXPECT_EQ(rc, 0) << out;
  return rc == 0 ? json::parse(out.substr(out.find('{'))) : json::object();
}

TEST(Rejection, EachBadScanIsRejectedWithItsReasonAndNothingStoredIsLost) {
  const testing_support::ScratchDir scratch("reject");  // removed unless the test failed
  const fs::path& dir = scratch.path();
  std::ofstream(dir / "fleet.yaml") << "fleet: t\nrobots:\n  - id: rosi-1\n";
  ReservedDomain domain;
  std::vector<std::string> master_argv = {bin("comap-master"), "--store", (dir / "m.db").string(),
                                          "--fleet", (dir / "fleet.yaml").string()};
  for (const auto& f : domain.flags()) master_argv.push_back(f);
  auto master = std::make_unique<ChildProcess>(master_argv, (dir / "master.log").string());

  dds::Participant participant(
      {static_cast<dds_domainid_t>(domain.id()), source_path("deployments/cyclone/loopback.xml")});
  dds::Writer<comap_msg_Scan> scans(participant, dds::scan_qos());
  dds::Reader<comap_msg_ScanAck> acks(participant, dds::reliable_qos());
  dds::WaitSet waitset(participant);
  waitset.attach_data(acks.get());

  struct Case {
    std::string expected_reason;
    std::function<void(scan::ScanRecord&, comap_msg_Scan&)> corrupt;
  };
  const std::vector<Case> cases = {
      {"", [](scan::ScanRecord&, comap_msg_Scan&) {}},  // the valid one, stored first
      {"unknown_robot", [](scan::ScanRecord& r, comap_msg_Scan&) { r.robot_id = "intruder"; }},
      {"non_finite", [](scan::ScanRecord& r, comap_msg_Scan&) { r.image.beam_angles[3] = NAN; }},
      {"non_finite",
       [](scan::ScanRecord& r, comap_msg_Scan&) { r.image.row_angles[1] = INFINITY; }},
      {"non_rigid_pose",
       [](scan::ScanRecord&, comap_msg_Scan& m) { m.T_world_robot.rotation_xyzw[3] = 1.7; }},
      {"bad_size", [](scan::ScanRecord& r, comap_msg_Scan&) { r.image.ranges.pop_back(); }},
      {"oversized",
       [](scan::ScanRecord& r, comap_msg_Scan&) {
         range::RosiModel big;
         big.rows = 2000;
         big.beams = 100;
         r.image = big.empty_image();
         r.image.ranges.assign(r.image.size(), 2.0f);
       }},
  };
  for (std::uint32_t i = 0; i < cases.size(); ++i) {
    scan::ScanRecord record = valid_scan(i);
    comap_msg_Scan dummy{};
    cases[i].corrupt(record, dummy);
    dds::WireScan wire(record);
    if (dummy.T_world_robot.rotation_xyzw[3] != 0)
      wire.msg().T_world_robot.rotation_xyzw[3] = dummy.T_world_robot.rotation_xyzw[3];
    scans.write(wire.msg());
  }
  std::map<std::pair<std::string, std::uint32_t>, comap_msg_ScanAck> received;
  const auto deadline = std::chrono::steady_clock::now() + seconds(30);
  while (received.size() < cases.size() && std::chrono::steady_clock::now() < deadline) {
    waitset.wait(0.5);
    acks.take_each([&](const comap_msg_ScanAck& ack, const dds_sample_info_t&) {
      received[{ack.robot_id, ack.seq}] = ack;
    });
  }
  ASSERT_EQ(received.size(), cases.size()) << master->output();
  for (std::uint32_t i = 0; i < cases.size(); ++i) {
    const std::string robot = i == 1 ? "intruder" : "rosi-1";
    const auto& ack = received.at({robot, i});
    if (cases[i].expected_reason.empty()) {
      EXPECT_EQ(ack.status, comap_msg_ACK_STORED);
    } else {
      EXPECT_EQ(ack.status, comap_msg_ACK_REJECTED) << i;
      EXPECT_EQ(std::string(ack.reason).rfind(cases[i].expected_reason, 0), 0u)
          << "case " << i << ": " << ack.reason;
    }
  }
  ASSERT_TRUE(master->running()) << master->output();
  const json s = stats(domain, (dir / "q1.log").string());
  EXPECT_EQ(s["scans"], 1);
  EXPECT_EQ(s["rejected"], cases.size() - 1);
  EXPECT_EQ(s["rejected_by_reason"]["non_finite"], 2);
  for (const char* reason : {"unknown_robot", "non_rigid_pose", "bad_size", "oversized"})
    EXPECT_EQ(s["rejected_by_reason"][reason], 1) << reason;
  // The master logged each reason.
  EXPECT_NE(master->output().find("rejected scan intruder#1: unknown_robot"), std::string::npos)
      << master->output();

  // Like a slave, release every acknowledged scan (else a restarted master would receive the
  // rejected ones again from the writer's transient-local history).
  for (const auto& [key, ack] : received) {
    comap_msg_Scan k{};
    std::snprintf(k.robot_id, sizeof k.robot_id, "%s", key.first.c_str());
    k.seq = key.second;
    scans.unregister(k);
  }
  // Restarted, it still has the stored scan and the counters.
  master->signal(SIGINT);
  ASSERT_EQ(master->wait_for(seconds(15)), std::optional<int>(0));
  master = std::make_unique<ChildProcess>(master_argv, (dir / "master2.log").string());
  const json again = stats(domain, (dir / "q2.log").string());
  EXPECT_EQ(again["scans"], 1);
  EXPECT_EQ(again["rejected_by_reason"], s["rejected_by_reason"]);
}

}  // namespace rejection_test
}  // namespace comap::testing_support
