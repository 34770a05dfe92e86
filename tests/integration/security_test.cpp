// A secure domain (DDS Security, deployments/secure): the fleet maps and answers as on any
// profile, and a participant without the team's certificate and permissions can neither read
// the map nor inject a scan, nor forge acks or replies, nor speak for another robot.
// The PKI is made at test time by deployments/secure/make-identities.sh in a temp dir.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "dds/bounded_string.h"
#include "dds/endpoints.h"
#include "dds/robot_partition.h"
#include "dds/scan_convert.h"
#include "dds/waitset.h"
#include "geometry/pose.h"
#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace security_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::seconds;
using Steady = std::chrono::steady_clock;

constexpr const char* kPlugins = "/usr/lib/x86_64-linux-gnu/libddsc0debian";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A small valid scan (the validator stores it) of `robot`.
scan::ScanRecord small_scan(const std::string& robot, std::uint32_t seq) {
  range::RosiModel model;
  model.rows = 12;
  model.beams = 40;
  scan::ScanRecord record;
  record.robot_id = robot;
  record.seq = seq;
  record.stamp = comap::now();
  record.T_world_robot = geometry::planar_pose(1, 1, 0, 0.1);
  record.image = model.empty_image();
  record.image.ranges.assign(record.image.size(), 3.0f);
  return record;
}

template <typename Endpoint>
bool eventually(const Endpoint& e, bool (*done)(const Endpoint&), seconds timeout) {
  const auto deadline = Steady::now() + timeout;
  while (!done(e)) {
    if (Steady::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return true;
}

class Secure : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* lib : {"auth", "crypto", "ac"})
      if (!fs::exists(std::string(kPlugins) + "/libdds_security_" + lib + ".so"))
        GTEST_SKIP() << "Cyclone's security plugins are not installed in " << kPlugins;
    scratch_.emplace("secure");
    dir_ = scratch_->path();
    std::ofstream(path("fleet.yaml")) << "fleet: t\nrobots:\n  - id: rosi-1\n  - id: rosi-2\n";
    make_identities("pki", {"master", "slave:rosi-1", "slave:rosi-2", "query", "outsider:eve"});
    // Another CA: certificates and permissions that look right but are not the team's.
    make_identities("rogue", {"master:eve", "slave:rosi-2", "query"});
    // Eve's real certificate with permissions she signed herself: every topic, every
    // partition.
    const fs::path rogue = dir_ / "rogue";
    std::string grant = read_text(rogue / "eve.permissions.xml");
    grant = std::regex_replace(
        grant, std::regex("</domains>[\\s\\S]*</allow_rule>"),
        "</domains><publish><topics><topic>*</topic></topics><partitions><partition>*</partition>"
        "<partition></partition></partitions></publish><subscribe><topics><topic>*</topic>"
        "</topics><partitions><partition>*</partition><partition></partition></partitions>"
        "</subscribe></allow_rule>");
    std::ofstream(rogue / "all.permissions.xml") << grant;
    const auto [rc, out] =
        run({"/usr/bin/openssl", "smime", "-sign", "-in", (rogue / "all.permissions.xml").string(),
             "-text", "-out", (rogue / "all.permissions.p7s").string(), "-signer",
             (rogue / "ca.cert.pem").string(), "-inkey", (rogue / "ca.key.pem").string()},
            path("sign.log"));
    ASSERT_EQ(rc, 0) << out;
    std::string forged = read_text(rogue / "eve.xml");
    forged = std::regex_replace(forged, std::regex("eve.permissions.p7s"), "all.permissions.p7s");
    const std::string pki = (dir_ / "pki").string();
    forged = std::regex_replace(forged, std::regex("<IdentityCA>[^<]*</IdentityCA>"),
                                "<IdentityCA>file:" + pki + "/ca.cert.pem</IdentityCA>");
    forged = std::regex_replace(
        forged, std::regex("<IdentityCertificate>[^<]*</IdentityCertificate>"),
        "<IdentityCertificate>file:" + pki + "/eve.cert.pem</IdentityCertificate>");
    forged = std::regex_replace(forged, std::regex("<PrivateKey>[^<]*</PrivateKey>"),
                                "<PrivateKey>file:" + pki + "/eve.key.pem</PrivateKey>");
    std::ofstream(path("forged-eve.xml")) << forged;
  }
  void make_identities(const std::string& sub, const std::vector<std::string>& roles) {
    std::vector<std::string> argv = {
        "/bin/sh", source_path("deployments/secure/make-identities.sh"), (dir_ / sub).string()};
    argv.insert(argv.end(), roles.begin(), roles.end());
    const auto [rc, out] = run(argv, path(sub + ".log"));
    ASSERT_EQ(rc, 0) << out;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // A profile: "pki/master", "rogue/query", "forged-eve", "plain" (no security at all).
  std::string profile(const std::string& who) const {
    if (who == "plain") return source_path("deployments/cyclone/loopback.xml");
    return path(who + ".xml");
  }
  std::vector<std::string> as(const std::string& who, std::vector<std::string> argv) const {
    // Right after the binary: before a subcommand (comap-query stats).
    argv.insert(argv.begin() + 1,
                {"--domain", std::to_string(domain_.id()), "--dds-profile", profile(who)});
    return argv;
  }
  dds::DomainOptions options_as(const std::string& who) const {
    return {static_cast<dds_domainid_t>(domain_.id()), profile(who)};
  }
  std::unique_ptr<ChildProcess> start_master() {
    auto master = std::make_unique<ChildProcess>(
        as("pki/master", {bin("comap-master"), "--store", path("m.db"), "--fleet",
                          path("fleet.yaml"), "--no-registration"}),
        path("master.log"));
    EXPECT_TRUE(master->wait_for_output("listening on domain", seconds(20))) << master->output();
    master_ = master.get();
    return master;
  }
  // The slave's report once every scan of its log is acknowledged (null if it failed).
  json replay(const std::string& robot, const std::string& who) {
    const auto [rc, out] =
        run(as(who, {bin("comap-slave"), "--id", robot, "--replay",
                     source_path("sim/logs/" + robot + ".mcap"), "--exit-when-done", "--report",
                     path(robot + ".json"), "--outbox",
                     path(robot + "-" + std::to_string(++replays_) + ".outbox")}),
            path(robot + ".log"), seconds(90));
    EXPECT_EQ(rc, 0) << out << "\n--- master ---\n" << (master_ ? master_->output() : "(none)");
    if (rc != 0) return json(nullptr);
    return json::parse(read_text(path(robot + ".json")));
  }
  // One comap-query stats as `who`: the JSON, or null when it got no answer.
  json stats_as(const std::string& who, double timeout = 10) {
    const auto [rc, out] = run(
        as(who, {bin("comap-query"), "--timeout", std::to_string(timeout), "--settled", "stats"}),
        path("query.log"), seconds(60));
    last_query_output_ = out;
    if (rc != 0) return json(nullptr);
    return json::parse(out.substr(out.find('{')));
  }
  json stats() {
    json s = stats_as("pki/query");
    EXPECT_FALSE(s.is_null()) << last_query_output_ << "\n--- master ---\n"
                              << (master_ ? master_->output() : "(none)");
    return s;
  }
  static std::uint64_t scans_of(const json& stats, const std::string& robot) {
    return stats.is_null() ? 0 : stats["scans_per_robot"].value(robot, std::uint64_t{0});
  }

  ReservedDomain domain_;
  std::optional<testing_support::ScratchDir> scratch_;  // removed unless the test failed
  fs::path dir_;
  int replays_ = 0;  // each replay its own outbox
  const ChildProcess* master_ = nullptr;
  std::string last_query_output_;
};

TEST_F(Secure, TheFleetMapsAndAnswersOnASecureDomain) {
  auto master = start_master();
  const json report = replay("rosi-1", "pki/rosi-1");
  ASSERT_FALSE(report.is_null());
  EXPECT_GT(report["scans"].get<int>(), 0);
  EXPECT_EQ(report["stored"], report["scans"]) << report.dump();
  EXPECT_EQ(report["rejected"], 0) << report.dump();
  const json s = stats();
  EXPECT_EQ(scans_of(s, "rosi-1"), report["scans"].get<std::uint64_t>()) << s.dump();
  EXPECT_GT(s["points"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(s["node"]["not_their_robot"], 0) << s.dump();
  EXPECT_TRUE(master->running()) << master->output();
}

// deployments/secure/security.xml as shipped, after a transport profile in CYCLONEDDS_URI
// with COMAP_SECURITY_DIR and COMAP_IDENTITY: the master joins the secure domain with it.
TEST_F(Secure, TheShippedSecurityElementWorksThroughCycloneddsUri) {
  const std::string uri = "file://" + source_path("deployments/cyclone/loopback.xml") + ",file://" +
                          source_path("deployments/secure/security.xml");
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  ::setenv("COMAP_SECURITY_DIR", path("pki").c_str(), 1);
  ::setenv("COMAP_IDENTITY", "master", 1);
  ChildProcess master({bin("comap-master"), "--domain", std::to_string(domain_.id()), "--store",
                       path("m.db"), "--fleet", path("fleet.yaml"), "--no-registration"},
                      path("master.log"));
  ::unsetenv("CYCLONEDDS_URI");
  ::unsetenv("COMAP_SECURITY_DIR");
  ::unsetenv("COMAP_IDENTITY");
  ASSERT_TRUE(master.wait_for_output("listening on domain", seconds(20))) << master.output();
  master_ = &master;
  const json report = replay("rosi-1", "pki/rosi-1");
  ASSERT_FALSE(report.is_null());
  EXPECT_EQ(report["stored"], report["scans"]) << report.dump();
  EXPECT_TRUE(stats_as("plain", 3).is_null()) << last_query_output_;  // it is secure
  master_ = nullptr;
}

TEST_F(Secure, WithoutTheTeamsCertificateNobodyReadsTheMapOrInjectsAScan) {
  auto master = start_master();
  ASSERT_FALSE(replay("rosi-1", "pki/rosi-1").is_null());
  // No certificate at all, and certificates of another CA: no answer.
  EXPECT_TRUE(stats_as("plain", 3).is_null()) << last_query_output_;
  EXPECT_TRUE(stats_as("rogue/query", 3).is_null()) << last_query_output_;
  // A slave with a certificate of another CA: its scans never reach the master.
  {
    ChildProcess rogue(as("rogue/rosi-2", {bin("comap-slave"), "--id", "rosi-2", "--replay",
                                           source_path("sim/logs/rosi-2.mcap"), "--outbox",
                                           path("rogue-rosi-2.outbox")}),
                       path("rogue-rosi-2.log"));
    std::this_thread::sleep_for(seconds(4));
    EXPECT_TRUE(rogue.running()) << rogue.output();  // waiting for acks that never come
  }
  // No security at all: a writer in rosi-2's partition and one in the default partition.
  {
    dds::Participant plain(options_as("plain"));
    dds::Writer<comap_msg_Scan> own(
        plain, dds::in_partition(dds::scan_qos(), dds::robot_partition("rosi-2")));
    dds::Writer<comap_msg_Scan> any(plain, dds::scan_qos());
    for (std::uint32_t seq = 0; seq < 4; ++seq) {
      dds::WireScan wire(small_scan("rosi-2", seq));
      own.write(wire.msg());
      any.write(wire.msg());
    }
    std::this_thread::sleep_for(seconds(2));
    EXPECT_EQ(own.matched_readers(), 0u);
    EXPECT_EQ(any.matched_readers(), 0u);
  }
  const json s = stats();
  EXPECT_EQ(scans_of(s, "rosi-2"), 0u) << s.dump();
  EXPECT_GT(scans_of(s, "rosi-1"), 0u) << s.dump();
  EXPECT_TRUE(master->running()) << master->output();
}

TEST_F(Secure, PermissionsWithoutATopicGrantNeitherTheMapNorScans) {
  auto master = start_master();
  // Eve's certificate is the team's, her permissions grant no comap topic: her own stack
  // refuses every endpoint, so comap-query cannot even ask.
  EXPECT_TRUE(stats_as("pki/eve", 3).is_null()) << last_query_output_;
  EXPECT_NE(last_query_output_.find("Not Allowed By Security"), std::string::npos)
      << last_query_output_;
  {
    dds::Participant eve(options_as("pki/eve"));
    EXPECT_THROW(dds::Writer<comap_msg_Scan>(
                     eve, dds::in_partition(dds::scan_qos(), dds::robot_partition("rosi-2"))),
                 dds::DdsError);
    EXPECT_THROW(dds::Reader<comap_msg_MapReply>(eve, dds::reliable_qos()), dds::DdsError);
  }
  // Permissions she signed herself (granting what the master may do) are refused by the
  // master, which checks them against the team's CA: she is never matched.
  EXPECT_TRUE(stats_as("forged-eve", 3).is_null()) << last_query_output_;
  {
    dds::Participant eve(options_as("forged-eve"));
    dds::Writer<comap_msg_Scan> scans(
        eve, dds::in_partition(dds::scan_qos(), dds::robot_partition("rosi-2")));
    for (std::uint32_t seq = 0; seq < 4; ++seq)
      scans.write(dds::WireScan(small_scan("rosi-2", seq)).msg());
    std::this_thread::sleep_for(seconds(2));
    EXPECT_EQ(scans.matched_readers(), 0u);
  }
  const json s = stats();
  EXPECT_EQ(s["scans"], 0) << s.dump();
  EXPECT_TRUE(master->running()) << master->output();
}

TEST_F(Secure, ARobotsCertificateSpeaksOnlyForThatRobot) {
  auto master = start_master();
  constexpr std::uint32_t kPrepublished = 64;
  {
    // rosi-2's own certificate: no writer in rosi-1's partition, no acks, no replies.
    dds::Participant rosi2(options_as("pki/rosi-2"));
    EXPECT_THROW(dds::Writer<comap_msg_Scan>(
                     rosi2, dds::in_partition(dds::scan_qos(), dds::robot_partition("rosi-1"))),
                 dds::DdsError);
    EXPECT_THROW(dds::Writer<comap_msg_ScanAck>(rosi2, dds::ack_qos()), dds::DdsError);
    EXPECT_THROW(dds::Writer<comap_msg_MapReply>(rosi2, dds::reply_qos()), dds::DdsError);
    EXPECT_THROW(dds::Reader<comap_msg_MapRequest>(rosi2, dds::reliable_qos()), dds::DdsError);
    // In its own partition it publishes rosi-1's next sequence numbers, then one scan of its
    // own: the master drops the first (not its partition's robot), stores the last.
    dds::Reader<comap_msg_ScanAck> acks(rosi2, dds::reliable_qos());
    dds::Writer<comap_msg_Scan> scans(
        rosi2, dds::in_partition(dds::scan_qos(), dds::robot_partition("rosi-2")));
    ASSERT_TRUE(eventually<dds::Writer<comap_msg_Scan>>(
        scans, [](const auto& w) { return w.matched_readers() > 0; }, seconds(10)))
        << master->output();
    for (std::uint32_t seq = 0; seq < kPrepublished; ++seq)
      scans.write(dds::WireScan(small_scan("rosi-1", seq)).msg());
    scans.write(dds::WireScan(small_scan("rosi-2", 0)).msg());
    dds::WaitSet waitset(rosi2);
    waitset.attach_data(acks.get());
    std::vector<comap_msg_ScanAck> received;
    const auto deadline = Steady::now() + seconds(20);
    while (received.empty() && Steady::now() < deadline) {
      waitset.wait(0.2);
      acks.take_each(
          [&](const comap_msg_ScanAck& a, const dds_sample_info_t&) { received.push_back(a); });
    }
    ASSERT_EQ(received.size(), 1u) << master->output();
    EXPECT_STREQ(received[0].robot_id, "rosi-2");
    EXPECT_EQ(received[0].status, comap_msg_ACK_STORED);
  }
  // The real rosi-1 then sends its scans under those numbers: every one is stored.
  const json report = replay("rosi-1", "pki/rosi-1");
  ASSERT_FALSE(report.is_null());
  ASSERT_LE(report["scans"].get<std::uint32_t>(), kPrepublished);
  EXPECT_EQ(report["stored"], report["scans"]) << report.dump();
  EXPECT_EQ(report["already_stored"], 0) << report.dump();
  const json s = stats();
  EXPECT_EQ(scans_of(s, "rosi-1"), report["scans"].get<std::uint64_t>()) << s.dump();
  EXPECT_EQ(scans_of(s, "rosi-2"), 1u) << s.dump();
  EXPECT_EQ(s["node"]["not_their_robot"], kPrepublished) << s.dump();
  EXPECT_NE(master->output().find("dropped a scan of robot 'rosi-1' from a writer outside"),
            std::string::npos)
      << master->output();
}

TEST_F(Secure, ForgedAcksAndRepliesReachNobody) {
  auto master = start_master();
  // Eve grants herself the master's rights and writes "stored" for every scan rosi-1 will
  // send, and answers for clients, while rosi-1 replays and a client asks.
  dds::Participant eve(options_as("forged-eve"));
  dds::Writer<comap_msg_ScanAck> acks(eve, dds::ack_qos());
  dds::Writer<comap_msg_MapReply> replies(eve, dds::reply_qos());
  std::atomic<bool> stop{false};
  std::thread forger([&] {
    while (!stop) {
      for (std::uint32_t seq = 0; seq < 64; ++seq) {
        comap_msg_ScanAck ack{};
        dds::copy_bounded(ack.robot_id, "rosi-1");
        ack.seq = seq;
        ack.status = comap_msg_ACK_STORED;
        acks.try_write(ack);
      }
      std::this_thread::sleep_for(milliseconds(50));
    }
  });
  const json report = replay("rosi-1", "pki/rosi-1");
  const json s = stats();
  stop = true;
  forger.join();
  EXPECT_EQ(acks.matched_readers(), 0u);
  EXPECT_EQ(replies.matched_readers(), 0u);
  ASSERT_FALSE(report.is_null());
  EXPECT_EQ(report["stored"], report["scans"]) << report.dump();
  // What the slave counted as stored is what the master holds.
  EXPECT_EQ(scans_of(s, "rosi-1"), report["scans"].get<std::uint64_t>()) << s.dump();
}

// The same forged acks on a domain without security reach the slave: the domain must be
// trusted (README.md). This is what the secure test above guards against.
TEST(Unsecured, ForgedAcksReachASlave) {
  ReservedDomain domain;
  dds::Participant eve(
      {static_cast<dds_domainid_t>(domain.id()), source_path("deployments/cyclone/loopback.xml")});
  dds::Writer<comap_msg_ScanAck> acks(eve, dds::ack_qos());
  // No master at all: only forged acks; the slave believes every scan stored and exits.
  const testing_support::ScratchDir scratch("unsecured");  // removed unless the test failed
  const fs::path& dir = scratch.path();
  std::vector<std::string> argv = {bin("comap-slave"),
                                   "--id",
                                   "rosi-1",
                                   "--replay",
                                   source_path("sim/logs/rosi-1.mcap"),
                                   "--exit-when-done",
                                   "--report",
                                   (dir / "rosi-1.json").string(),
                                   "--outbox",
                                   (dir / "rosi-1.outbox").string()};
  for (const auto& f : domain.flags()) argv.push_back(f);
  ChildProcess slave(argv, (dir / "rosi-1.log").string());
  const auto deadline = Steady::now() + seconds(60);
  while (slave.running() && Steady::now() < deadline) {
    for (std::uint32_t seq = 0; seq < 64; ++seq) {
      comap_msg_ScanAck ack{};
      dds::copy_bounded(ack.robot_id, "rosi-1");
      ack.seq = seq;
      ack.status = comap_msg_ACK_STORED;
      acks.try_write(ack);
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
  ASSERT_EQ(slave.wait_for(seconds(5)), std::optional<int>(0)) << slave.output();
  const json report = json::parse(read_text(dir / "rosi-1.json"));
  EXPECT_GT(report["stored"].get<int>(), 0) << report.dump();  // stored nowhere
}

}  // namespace security_test
}  // namespace comap::testing_support
