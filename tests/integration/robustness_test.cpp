// What one participant can do to a real master (a process) must not stop, starve or fool it:
// a reader that never takes its replies or acknowledgements, a flood of bad scans, a signal
// sent once to a process a script started in the background.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "dds/bounded_string.h"
#include "dds/endpoints.h"
#include "dds/robot_partition.h"
#include "dds/scan_convert.h"
#include "geometry/pose.h"
#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace robustness_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::seconds;
using Steady = std::chrono::steady_clock;

class Robustness : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.emplace("robust");
    dir_ = scratch_->path();
    std::ofstream(path("fleet.yaml")) << "fleet: t\nrobots:\n  - id: rosi-1\n  - id: rosi-2\n";
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  dds::DomainOptions domain_options() const {
    return {static_cast<dds_domainid_t>(domain_.id()),
            source_path("deployments/cyclone/loopback.xml")};
  }
  std::vector<std::string> with_domain(std::vector<std::string> argv) const {
    for (const auto& f : domain_.flags()) argv.push_back(f);
    return argv;
  }
  // A client process whose reader on `topic` never takes (tests/tools/stuck-reader).
  std::unique_ptr<ChildProcess> stuck_reader(const std::string& topic) {
    auto p = std::make_unique<ChildProcess>(
        with_domain({bin("comap-stuck-reader"), "--topic", topic}), path("stuck.log"));
    EXPECT_TRUE(p->wait_for_output("stuck reader on", seconds(10))) << p->output();
    return p;
  }
  std::unique_ptr<ChildProcess> start_master() {
    auto master = std::make_unique<ChildProcess>(
        with_domain({bin("comap-master"), "--store", path("m.db"), "--fleet", path("fleet.yaml")}),
        path("master.log"));
    EXPECT_TRUE(master->wait_for_output("listening on domain", seconds(20))) << master->output();
    master_ = master.get();
    return master;
  }
  // The slave's exit status once every scan of its log is acknowledged.
  int replay(const std::string& robot, const std::string& log) {
    const auto [rc, out] = run(with_domain({bin("comap-slave"), "--id", robot, "--replay",
                                            source_path(log), "--outbox", path(robot + ".outbox"),
                                            "--exit-when-done", "--report", path(robot + ".json")}),
                               path(robot + ".log"), seconds(90));
    EXPECT_EQ(rc, 0) << out << "\n--- master ---\n" << (master_ ? master_->output() : "(none)");
    return rc;
  }
  // One comap-query; the JSON it printed (null when it failed) and how long it took.
  std::pair<json, double> query(const std::vector<std::string>& args, double timeout = 10) {
    std::vector<std::string> argv = with_domain({bin("comap-query")});
    argv.insert(argv.end(), {"--timeout", std::to_string(timeout)});
    argv.insert(argv.end(), args.begin(), args.end());
    const auto start = Steady::now();
    const auto [rc, out] =
        run(argv, path("query.log"), seconds(60) + seconds(static_cast<int>(timeout)));
    const double took = std::chrono::duration<double>(Steady::now() - start).count();
    if (rc != 0) return {json(nullptr), took};
    return {json::parse(out.substr(out.find_first_of("[{"))), took};
  }

  void flood_with_bad_scans(bool full_size);
  // A scan of a robot outside the fleet (rejected, and acknowledged as such), 1 x 1 or of
  // the full RoSi size.
  static scan::ScanRecord bad_scan(bool full_size) {
    range::RosiModel model;
    if (!full_size) model.beams = model.rows = 1;
    scan::ScanRecord bad;
    bad.robot_id = "intruder";
    bad.image = model.empty_image();
    bad.image.ranges.assign(bad.image.size(), 2.0f);
    return bad;
  }

  ReservedDomain domain_;
  std::optional<testing_support::ScratchDir> scratch_;  // removed unless the test failed
  fs::path dir_;
  const ChildProcess* master_ = nullptr;  // the running master, for failure messages
};

long rss_kib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long value = -1;
  while (status >> key)
    if (key == "VmRSS:") return status >> value, value;
  return -1;
}

TEST_F(Robustness, AReaderThatNeverTakesItsRepliesStopsNobody) {
  auto master = start_master();
  ASSERT_EQ(replay("rosi-1", "sim/logs/rosi-1.mcap"), 0);
  const auto stuck = stuck_reader("comap/map_reply");
  // Point exports of the map are megabytes each: far beyond what the writer would hold for a
  // reader that does not acknowledge.
  for (int i = 0; i < 6; ++i) {
    const auto [answer, took] =
        query({"--settled", "export", "--out", path("map.ply")}, kSettleSeconds);
    ASSERT_FALSE(answer.is_null()) << "export " << i << " unanswered; " << master->output();
    EXPECT_GT(answer.value("points", 0), 100000);
    std::printf("[ measured ] export %d answered in %.2f s\n", i, took);
  }
  const auto [stats, took] = query({"stats"});
  ASSERT_FALSE(stats.is_null()) << master->output();
  EXPECT_EQ(stats["node"]["replies_timed_out"], 0) << stats.dump();
  EXPECT_TRUE(master->running()) << master->output();
}

TEST_F(Robustness, AReaderThatNeverTakesTheAcksStopsNobody) {
  auto master = start_master();
  const auto stuck = stuck_reader("comap/scan_ack");
  {  // 5,000 rejected scans: 5,000 acks the stuck reader never takes
    dds::Participant participant(domain_options());
    dds::Writer<comap_msg_Scan> writer(participant, dds::scan_qos());
    scan::ScanRecord bad = bad_scan(false);
    for (std::uint32_t seq = 0; seq < 5000; ++seq) {
      bad.seq = seq;
      writer.write(dds::WireScan(bad).msg());
    }
    EXPECT_TRUE(writer.wait_for_acks(30.0));
  }
  ASSERT_EQ(replay("rosi-1", "sim/logs/rosi-1.mcap"), 0);
  ASSERT_EQ(replay("rosi-2", "sim/logs/rosi-2.mcap"), 0);
  const auto [stats, took] = query({"--settled", "stats"}, kSettleSeconds);
  ASSERT_FALSE(stats.is_null()) << master->output();
  EXPECT_EQ(stats["scans"], 15) << stats.dump();
  EXPECT_EQ(stats["rejected"], 5000) << stats.dump();
  EXPECT_EQ(stats["node"]["acks_timed_out"], 0) << stats.dump();
  EXPECT_TRUE(master->running());
}

// A master whose first acknowledgement of every scan is lost (this test plays the master: it
// answers only the second copy of each scan). The slave's resend timer must send each scan
// again and finish; a slave without it would wait for ever.
TEST_F(Robustness, ALostAcknowledgementIsHealedByTheSlavesResend) {
  dds::Participant participant(domain_options());
  dds::Reader<comap_msg_Scan> scans(participant,
                                    dds::in_default_and_robot_partitions(dds::scan_reader_qos()));
  dds::Writer<comap_msg_ScanAck> acks(participant, dds::ack_qos());
  std::atomic<bool> done{false};
  std::map<std::uint32_t, int> copies;
  std::thread fake_master([&] {
    while (!done) {
      scans.take_each([&](const comap_msg_Scan& scan, const dds_sample_info_t&) {
        if (++copies[scan.seq] < 2) return;  // the first copy's ack is "lost"
        comap_msg_ScanAck ack{};
        dds::copy_bounded(ack.robot_id, scan.robot_id);
        ack.seq = scan.seq;
        ack.status = copies[scan.seq] == 2 ? comap_msg_ACK_STORED : comap_msg_ACK_DUPLICATE;
        acks.write(ack);
      });
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const auto [rc, out] = run(
      with_domain({bin("comap-slave"), "--id", "rosi-1", "--replay",
                   source_path("sim/logs/rosi-1.mcap"), "--outbox", path("rosi-1.outbox"),
                   "--exit-when-done", "--resend-after", "0.5", "--report", path("rosi-1.json")}),
      path("rosi-1.log"), seconds(60));
  done = true;
  fake_master.join();
  ASSERT_EQ(rc, 0) << out;
  const json report = json::parse(std::ifstream(path("rosi-1.json")));
  EXPECT_EQ(report["stored"], 8) << report.dump();
  EXPECT_EQ(report["pending"], 0) << report.dump();
  EXPECT_GE(report["resends"], 8) << report.dump();
  for (const auto& [seq, n] : copies) EXPECT_GE(n, 2) << "scan " << seq;
}

// Scans from a robot outside the fleet, as fast as one writer can send them: full-size RoSi
// images (48,000 ranges each: the memory) or 1 x 1 images (the rate: the master's loop
// must not take scans until none are left while queries wait).
void Robustness::flood_with_bad_scans(bool full_size) {
  auto master = start_master();
  const long rss_before = rss_kib(master->pid());
  std::atomic<bool> flooding{true};
  std::atomic<long> peak{rss_before};
  std::atomic<std::uint64_t> sent{0};
  std::thread flood([&] {
    dds::Participant participant(domain_options());
    dds::Writer<comap_msg_Scan> writer(participant, dds::scan_qos());
    scan::ScanRecord bad = bad_scan(full_size);
    for (std::uint32_t seq = 0; flooding; ++seq) {
      bad.seq = seq;
      writer.try_write(dds::WireScan(bad).msg());
      ++sent;
      if (seq % 64 == 0) peak = std::max(peak.load(), rss_kib(master->pid()));
    }
  });
  std::this_thread::sleep_for(seconds(1));
  double slowest = 0;
  for (int i = 0; i < 8; ++i) {
    const auto [stats, took] = query({"stats"}, 5);
    EXPECT_FALSE(stats.is_null()) << "stats " << i << " unanswered under the flood";
    slowest = std::max(slowest, took);
  }
  flooding = false;
  flood.join();
  // Housekeeping hands the flood's memory back within a report period (5 s).
  std::this_thread::sleep_for(seconds(7));
  const long rss_after = rss_kib(master->pid());
  const auto [stats, took] = query({"stats"});
  ASSERT_FALSE(stats.is_null()) << master->output();
  std::printf(
      "[ measured ] %s: %llu bad scans sent, %llu rejected; slowest stats %.2f s; RSS %ld MiB "
      "before, %ld MiB peak, %ld MiB after\n",
      full_size ? "full-size" : "1 x 1", static_cast<unsigned long long>(sent.load()),
      static_cast<unsigned long long>(stats.value("rejected", 0ull)), slowest, rss_before / 1024,
      peak.load() / 1024, rss_after / 1024);
  EXPECT_GT(stats.value("rejected", 0), 100);
  EXPECT_LT(peak.load() - rss_before, 200 * 1024) << "the flood grew the master by over 200 MiB";
  // Full-size scans leave ~4 MiB behind. Tiny ones are not held to it: every scan is its own
  // instance (robot, seq), and the instances of a writer that never unregisters them stay in
  // the master's reader (~0.3 KiB each: 40,000 scans ~18 MiB, 183,000 ~46 MiB). Keeping an
  // unknown participant from writing at all is DDS Security's part (docs/architecture.md).
  if (full_size) {
    EXPECT_LT(rss_after - rss_before, 16 * 1024) << "the flood's memory stayed";
  }
  EXPECT_LT(slowest, 2.0) << "a stats query waited behind the flood";
  EXPECT_TRUE(master->running());
}

TEST_F(Robustness, AFloodOfFullSizeBadScansStarvesNoQueryAndLeavesNoMemoryBehind) {
  flood_with_bad_scans(true);
}

TEST_F(Robustness, AFloodOfTinyBadScansStarvesNoQuery) { flood_with_bad_scans(false); }

// A script that starts the robots in the background (SIGINT ignored, as a non-interactive
// shell does) and stops them with one SIGINT each: every process exits cleanly, with 0.
TEST_F(Robustness, OneSigintEndsEveryBackgroundStartedProcessCleanly) {
  const ChildProcess::Start background{true};
  ChildProcess master(
      with_domain({bin("comap-master"), "--store", path("m.db"), "--fleet", path("fleet.yaml")}),
      path("master.log"), background);
  ASSERT_TRUE(master.wait_for_output("listening on domain", seconds(20))) << master.output();
  ChildProcess slave(
      with_domain({bin("comap-slave"), "--id", "rosi-1", "--replay",
                   source_path("sim/logs/rosi-1.mcap"), "--outbox", path("rosi-1.outbox")}),
      path("slave.log"), background);
  ASSERT_TRUE(slave.wait_for_output("8/8 scans acknowledged", seconds(30))) << slave.output();
  ChildProcess camera(with_domain({bin("comap-sim"), "stereo-camera", "--scenario",
                                   source_path("sim/scenarios/office.yaml"), "--wait", "60"}),
                      path("camera.log"), background);
  std::this_thread::sleep_for(seconds(1));  // the camera waits for a stereo reader
  for (ChildProcess* p : {&slave, &camera, &master}) {
    p->signal(SIGINT);
    EXPECT_EQ(p->wait_for(seconds(15)), std::optional<int>(0)) << p->output();
  }
}

}  // namespace robustness_test
}  // namespace comap::testing_support
