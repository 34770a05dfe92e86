// The master node in one process: a test participant on the same domain sends scans,
// heartbeats and requests as slaves and clients would.
#include "master_node.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <thread>

#include "dds/bounded_string.h"
#include "dds/endpoints.h"
#include "dds/map_reply.h"
#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "dds/waitset.h"
#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::master {
namespace master_node_test {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;
using testing_support::ReservedDomain;
using testing_support::source_path;

class MasterNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.emplace("node");
    dir_ = scratch_->path();
    options_.domain = {static_cast<dds_domainid_t>(domain_.id()),
                       source_path("deployments/cyclone/loopback.xml")};
    options_.store_path = (dir_ / "m.db").string();
    options_.limits.allowed_robots = {"rosi-1", "rosi-2", "rosi-3"};
  }
  void TearDown() override { stop(); }

  void start() {
    node_ = std::make_unique<MasterNode>(options_);
    thread_ = std::thread([this] { node_->run(); });
    // The test's own participant: the domain already exists in this process (the node made
    // it from the profile), so it joins without one.
    client_ = std::make_unique<dds::Participant>(dds::DomainOptions{options_.domain.domain_id, ""});
  }
  void stop() {
    if (node_) node_->stop();
    if (thread_.joinable()) thread_.join();
    client_.reset();
    node_.reset();
  }

  // Every scan of a shipped log.
  static std::vector<dds::ScanSample> log_scans(const std::string& robot) {
    dds::ScanLogReader reader(source_path("sim/logs/" + robot + ".mcap"));
    std::vector<dds::ScanSample> scans;
    while (auto s = reader.next()) scans.push_back(std::move(s));
    return scans;
  }

  // Waits for `n` acknowledgements; returns them.
  static std::vector<comap_msg_AckStatus> acks(const dds::Participant& p,
                                               dds::Reader<comap_msg_ScanAck>& reader,
                                               std::size_t n) {
    dds::WaitSet waitset(p);
    waitset.attach_data(reader.get());
    std::vector<comap_msg_AckStatus> out;
    const auto deadline = Steady::now() + std::chrono::seconds(30);
    while (out.size() < n && Steady::now() < deadline) {
      waitset.wait(0.2);
      reader.take_each(
          [&](const comap_msg_ScanAck& a, const dds_sample_info_t&) { out.push_back(a.status); });
    }
    return out;
  }

  // The stats once the mapping thread has fused every acknowledged scan (acknowledgements
  // come once a scan is stored, before it is fused: node/mapping_worker.h).
  nlohmann::json settled_stats() const {
    const auto deadline = Steady::now() + std::chrono::seconds(30);
    nlohmann::json stats = node_->stats();
    while (stats["node"]["mapping_backlog"] != 0 && Steady::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      stats = node_->stats();
    }
    return stats;
  }

  static void wait_matched(const dds::Writer<comap_msg_Scan>& w) {
    const auto deadline = Steady::now() + std::chrono::seconds(10);
    while (w.matched_readers() == 0 && Steady::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  ReservedDomain domain_;
  std::optional<testing_support::ScratchDir> scratch_;  // removed unless the test failed
  fs::path dir_;
  MasterNodeOptions options_;
  std::unique_ptr<MasterNode> node_;
  std::unique_ptr<dds::Participant> client_;
  std::thread thread_;
};

TEST_F(MasterNodeTest, StoresAcknowledgesAndReloadsWhatItFused) {
  start();
  dds::Writer<comap_msg_Scan> scans(*client_, dds::scan_qos());
  dds::Reader<comap_msg_ScanAck> ack_reader(*client_, dds::reliable_qos());
  wait_matched(scans);
  const auto sent = log_scans("rosi-2");
  for (const auto& s : sent) scans.write(*s);
  const auto got = acks(*client_, ack_reader, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (const auto status : got) EXPECT_EQ(status, comap_msg_ACK_STORED);
  const auto stats = settled_stats();
  EXPECT_EQ(stats["node"]["mapping_backlog"], 0) << stats.dump();
  EXPECT_EQ(stats["scans"], sent.size());
  EXPECT_GT(stats["voxels"].get<int>(), 10000);
  const auto voxels = stats["voxels"];
  stop();
  start();
  EXPECT_EQ(node_->reloaded_scans(), sent.size());
  EXPECT_EQ(node_->stats()["voxels"], voxels);
}

TEST_F(MasterNodeTest, HeartbeatsFromBadOrUnknownIdsAreRefusedAndStatsStayReadable) {
  start();
  dds::Writer<comap_msg_SlaveStatus> status(*client_, dds::status_qos());
  const auto deadline = Steady::now() + std::chrono::seconds(10);
  const char* ids[] = {"rosi-1", "\xff\xfe", "rosi-2\nforged line", "not-in-fleet"};
  while (Steady::now() < deadline) {
    for (const char* id : ids) {
      comap_msg_SlaveStatus s{};
      dds::copy_bounded(s.robot_id, id);
      s.state = comap_msg_SLAVE_IDLE;
      status.write(s);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (node_->stats()["heartbeats_refused"].get<int>() >= 3) break;
  }
  const auto stats = node_->stats();
  EXPECT_NO_THROW((void)stats.dump()) << "stats must stay printable";
  ASSERT_TRUE(stats["slaves"].contains("rosi-1")) << stats["slaves"].dump();
  EXPECT_EQ(stats["slaves"].size(), 1u) << stats["slaves"].dump();
  EXPECT_GE(stats["heartbeats_refused"].get<int>(), 3);
}

TEST_F(MasterNodeTest, AMeshExportDoesNotHoldUpTheIngest) {
  start();
  dds::Writer<comap_msg_Scan> scans(*client_, dds::scan_qos());
  dds::Reader<comap_msg_ScanAck> ack_reader(*client_, dds::reliable_qos());
  dds::Writer<comap_msg_MapRequest> requests(*client_, dds::reliable_qos());
  dds::Reader<comap_msg_MapReply> replies(*client_, dds::reliable_qos());
  wait_matched(scans);
  // Two robots' scans stored: their mesh takes the export a while to rebuild.
  auto first = log_scans("rosi-1");
  for (auto& s : log_scans("rosi-2")) first.push_back(std::move(s));
  for (const auto& s : first) scans.write(*s);
  ASSERT_EQ(acks(*client_, ack_reader, first.size()).size(), first.size());

  comap_msg_MapRequest request{};
  dds::copy_bounded(request.client_id, "test");
  dds::copy_bounded(request.request_id, "mesh-1");
  request.query = comap_msg_QUERY_EXPORT;
  dds::copy_bounded(request.filter, "{\"mesh\": true}");
  while (requests.matched_readers() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  requests.write(request);
  // While the master rebuilds the mesh of every stored scan, new scans are stored and acked.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  auto more = log_scans("rosi-3");
  more.resize(2);
  for (const auto& s : more) scans.write(*s);
  ASSERT_EQ(acks(*client_, ack_reader, more.size()).size(), more.size());
  const auto acked = Steady::now();

  dds::ReplyAssembler assembler("test", "mesh-1");
  dds::WaitSet waitset(*client_);
  waitset.attach_data(replies.get());
  while (!assembler.complete()) {
    waitset.wait(0.5);
    replies.take_each(
        [&](const comap_msg_MapReply& r, const dds_sample_info_t&) { assembler.add(r); });
  }
  const auto answered = Steady::now();
  const dds::MapAnswer answer = assembler.take();
  ASSERT_TRUE(answer.ok) << answer.json;
  EXPECT_GT(answer.geometry.triangles.size(), 100000u);
  // The ingest finished first: it did not wait for the export.
  EXPECT_LT(acked, answered);
  std::printf("[ measured ] scans acked %.0f ms before the mesh export was answered\n",
              std::chrono::duration<double, std::milli>(answered - acked).count());
}

}  // namespace master_node_test
}  // namespace comap::master
