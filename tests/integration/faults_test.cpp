// What a failure of a robot, of the base station's disk or of the network must not cost: a
// scan. Real processes over Cyclone DDS on loopback (the shipped logs: rosi-1 has 8 scans,
// rosi-2 7). After each fault the master's store holds every scan of the logs exactly once,
// the map counted every valid return once, and where the master fuses as sent
// (--no-registration, so the map does not depend on the order scans arrived in) the map is
// the one fusing each scan once without any fault gives: the same voxels, points and bounds.
// (The master killed mid-replay is end_to_end_test.cpp's MasterKilledMidReplay...)
#include <errno.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "integration/netns.h"
#include "integration/process.h"
#include "map/scan_points.h"
#include "map/voxel_map.h"
#include "scan_store.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace faults_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::seconds;
using Steady = std::chrono::steady_clock;

constexpr double kVoxelSize = 0.035;  // given to every master here and to the reference map
const std::map<std::string, std::string> kLogs = {{"rosi-1", "sim/logs/rosi-1.mcap"},
                                                  {"rosi-2", "sim/logs/rosi-2.mcap"}};

// What the master must end with when every scan of `robots` arrived once: the scans, and the
// map fusing each once at the pose its slave sent (what --no-registration builds).
struct FaultFree {
  std::set<std::pair<std::string, std::uint32_t>> scans;
  std::uint64_t points = 0;
  std::size_t voxels = 0;
  Eigen::AlignedBox3f bounds;
};

FaultFree fault_free(const std::vector<std::string>& robots) {
  FaultFree out;
  map::VoxelMap map(kVoxelSize);
  for (const auto& robot : robots) {
    dds::ScanLogReader reader(source_path(kLogs.at(robot)));
    while (auto sample = reader.next()) {
      scan::ScanRecord record = dds::from_wire(*sample);
      out.scans.insert({robot, record.seq});
      map.insert(map::scan_points(record.image), record.T_world_sensor());
    }
  }
  out.points = map.points_inserted();
  out.voxels = map.size();
  out.bounds = map.bounds();
  return out;
}

// An ext4 file system in an image file, mounted with errors=remount-ro: where a disk error
// turns it read-only, trigger_error() does so on demand (/sys/fs/ext4/<device>/
// trigger_fs_error). The kernel then refuses every write with EROFS, also through files
// already open, and (Linux 6.x, "emergency_ro") keeps it so until it is unmounted, checked and
// mounted again, which remount() does. (A tmpfs cannot stand for it: `mount -o remount,ro`
// refuses, EBUSY, while a file on it is open for writing, as the store's are.)
class Ext4Disk {
 public:
  // `log`: the commands' output. error() says why when ok() is false.
  Ext4Disk(std::string image, std::string at, std::string log)
      : image_(std::move(image)), at_(std::move(at)), log_(std::move(log)) {
    fs::create_directories(at_);
    {
      std::ofstream(image_).close();
      fs::resize_file(image_, 24u << 20);
    }
    ok_ = command({"/usr/sbin/mkfs.ext4", "-q", "-F", image_}) && mount();
  }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  bool trigger_error() {
    std::ofstream out("/sys/fs/ext4/" + device_.substr(device_.rfind('/') + 1) +
                      "/trigger_fs_error");
    out << "comap fault test";
    out.close();
    if (!out) error_ = "cannot write /sys/fs/ext4/.../trigger_fs_error for " + device_;
    return static_cast<bool>(out);
  }
  // Unmounted (lazily: the master's files stay open on the old mount), checked and repaired
  // (e2fsck exit status 1: errors corrected) and mounted again on a new loop device.
  bool remount() {
    if (umount2(at_.c_str(), MNT_DETACH) != 0) {
      error_ = "umount " + at_ + ": " + std::strerror(errno);
      return false;
    }
    const auto [rc, out] = run({"/usr/sbin/e2fsck", "-fy", image_}, log_);
    if (rc != 0 && rc != 1) {
      error_ = "e2fsck: " + out;
      return false;
    }
    return mount();
  }

 private:
  bool command(const std::vector<std::string>& argv, std::string* out = nullptr) {
    const auto [rc, text] = run(argv, log_);
    if (rc != 0) error_ = argv[0] + ": " + text;
    if (out) *out = text;
    return rc == 0;
  }
  // On a loop device of its own, detached (lazily) at once so that it goes with the mount.
  bool mount() {
    std::string out;
    if (!command({"/usr/sbin/losetup", "-f", "--show", image_}, &out)) return false;
    device_ = out.substr(0, out.find('\n'));
    if (::mount(device_.c_str(), at_.c_str(), "ext4", 0, "errors=remount-ro") != 0) {
      error_ = "mount " + device_ + " at " + at_ + ": " + std::strerror(errno);
      command({"/usr/sbin/losetup", "-d", device_});
      return false;
    }
    return command({"/usr/sbin/losetup", "-d", device_});
  }

  std::string image_, at_, log_, device_;
  bool ok_ = false;
  std::string error_;
};

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.emplace("faults");
    dir_ = scratch_->path();
    std::ofstream(path("fleet.yaml")) << "fleet: t\nrobots:\n  - id: rosi-1\n  - id: rosi-2\n";
  }
  void TearDown() override {
    if (!mounted_.empty()) umount2(mounted_.c_str(), MNT_DETACH);
    hosts_.reset();  // its `ip` log is in dir_
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The domain flags, with the test's lossy Cyclone profile when `lossy`; on two hosts the
  // shipped LAN profile.
  std::vector<std::string> with_domain(std::vector<std::string> argv, bool lossy = false) const {
    argv.insert(argv.end(), {"--domain", std::to_string(domain_.id()), "--dds-profile",
                             hosts_  ? source_path("deployments/cyclone/lan.xml")
                             : lossy ? source_path("tests/integration/lossy-loopback.xml")
                                     : source_path("deployments/cyclone/loopback.xml")});
    return argv;
  }
  // argv as run on the master's host (the master, queries) or the slaves' host: as it is on
  // loopback; with two hosts in host A or B, on that host's veth (COMAP_DDS_INTERFACE).
  std::vector<std::string> placed(std::vector<std::string> argv, bool master_host) const {
    if (!hosts_) return argv;
    return hosts_->on(master_host, {"COMAP_DDS_INTERFACE=" + hosts_->veth(master_host)}, argv);
  }
  // From here on the master runs in one network namespace and the slaves in another (GTEST_SKIP
  // in the caller when this is false: the message is in hosts_->error()).
  bool on_two_hosts() {
    hosts_ = std::make_unique<TwoHosts>(dir_.string());
    return hosts_->ok();
  }
  std::unique_ptr<ChildProcess> start_master(const std::string& store,
                                             std::vector<std::string> flags = {},
                                             bool lossy = false) {
    std::vector<std::string> argv = {
        bin("comap-master"),       "--store", store, "--fleet", path("fleet.yaml"), "--voxel-size",
        std::to_string(kVoxelSize)};
    argv.insert(argv.end(), flags.begin(), flags.end());
    auto master =
        std::make_unique<ChildProcess>(placed(with_domain(argv, lossy), true),
                                       path("master-" + std::to_string(++masters_) + ".log"));
    EXPECT_TRUE(master->wait_for_output("listening on domain", seconds(20))) << master->output();
    return master;
  }
  // A slave replaying `robot`'s log with its outbox in the test directory; its report is
  // <robot>-<run>.json, its log <robot>-<run>.log.
  std::unique_ptr<ChildProcess> start_slave(const std::string& robot, const std::string& run,
                                            std::vector<std::string> flags = {},
                                            bool lossy = false) {
    std::vector<std::string> argv = {bin("comap-slave"),
                                     "--id",
                                     robot,
                                     "--replay",
                                     source_path(kLogs.at(robot)),
                                     "--outbox",
                                     path(robot + ".outbox"),
                                     "--report",
                                     path(robot + "-" + run + ".json")};
    argv.insert(argv.end(), flags.begin(), flags.end());
    return std::make_unique<ChildProcess>(placed(with_domain(argv, lossy), false),
                                          path(robot + "-" + run + ".log"));
  }
  json report(const std::string& robot, const std::string& run) {
    std::ifstream in(path(robot + "-" + run + ".json"));
    return in ? json::parse(in) : json(nullptr);
  }
  // comap-query with `args` (the test's own participant is lossless), null when it failed.
  // `settled` (--settled): every scan the master acknowledged is in the answer; progress
  // polls ask without it.
  json query(const std::vector<std::string>& args, bool settled = true) {
    std::vector<std::string> argv = with_domain({bin("comap-query")});
    if (settled) {
      const auto flags = settled_flags();
      argv.insert(argv.end(), flags.begin(), flags.end());
    } else {
      argv.insert(argv.end(), {"--timeout", "10"});
    }
    argv.insert(argv.end(), args.begin(), args.end());
    const auto [rc, out] = run(placed(argv, true), path("query.log"), kSettledRunTimeout);
    if (rc != 0) return json(nullptr);
    return json::parse(out.substr(out.find('{')));
  }
  json stats(bool settled = true) { return query({"stats"}, settled); }
  // The slave's exit status once done (-1: it did not finish in time).
  static int finish(ChildProcess& p, seconds timeout = seconds(90)) {
    const auto rc = p.wait_for(timeout);
    return rc ? *rc : -1;
  }

  // The master's store holds each scan of `expected` exactly once and nothing else.
  void expect_store_holds_each_once(const std::string& store, const FaultFree& expected) {
    ASSERT_TRUE(fs::exists(store)) << store;
    master::ScanStore s(store);
    std::map<std::pair<std::string, std::uint32_t>, int> copies;
    s.for_each([&](const master::StoredScan& scan) { ++copies[{scan.robot_id, scan.seq}]; });
    for (const auto& key : expected.scans)
      EXPECT_EQ(copies[key], 1) << key.first << "#" << key.second << " in the store";
    EXPECT_EQ(copies.size(), expected.scans.size());
    EXPECT_EQ(s.size(), expected.scans.size());
  }
  // The live map counted every valid return once; with `same_map`, it is the fault-free map.
  void expect_map(const json& stats, const FaultFree& expected, bool same_map) {
    ASSERT_FALSE(stats.is_null());
    EXPECT_EQ(stats["scans"], expected.scans.size()) << stats.dump();
    EXPECT_EQ(stats["points"].get<std::uint64_t>(), expected.points) << "a scan fused twice or not";
    if (!same_map) return;
    EXPECT_EQ(stats["voxels"].get<std::size_t>(), expected.voxels);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(stats["bounds"]["min"][i].get<double>(), expected.bounds.min()[i], 1e-5);
      EXPECT_NEAR(stats["bounds"]["max"][i].get<double>(), expected.bounds.max()[i], 1e-5);
    }
  }

  ReservedDomain domain_;
  std::optional<testing_support::ScratchDir> scratch_;  // removed unless the test failed
  fs::path dir_;
  std::unique_ptr<TwoHosts> hosts_;  // null: every process on loopback
  std::string mounted_;              // a file system this test mounted
  int masters_ = 0;
};

// The robot dies (kill -9) after taking all its scans, before any master is up: they are in
// its outbox only. Restarted with the same outbox, it sends them first, and the replay, which
// gives the same scans again, adds nothing.
TEST_F(Faults, ASlaveKilledBeforeAnyMasterCameSendsItsOutboxWhenRestarted) {
  const FaultFree expected = fault_free({"rosi-1"});
  auto first = start_slave("rosi-1", "1");
  ASSERT_TRUE(first->wait_for_output("scans are taken; 8 pending", seconds(20))) << first->output();
  first->signal(SIGKILL);
  ASSERT_EQ(first->wait_for(seconds(10)), std::optional<int>(128 + SIGKILL));

  auto master = start_master(path("m.db"), {"--no-registration"});
  auto second = start_slave("rosi-1", "2", {"--exit-when-done"});
  ASSERT_EQ(finish(*second), 0) << second->output() << "\n--- master ---\n" << master->output();
  const json r = report("rosi-1", "2");
  std::printf("[ measured ] restarted slave: %s\n", r.dump().c_str());
  EXPECT_EQ(r["restored"], 8) << r;
  EXPECT_EQ(r["published"], 8) << r;
  EXPECT_EQ(r["stored"], 8) << r;
  EXPECT_EQ(r["already_stored"], 0) << r;
  EXPECT_EQ(r["pending"], 0) << r;
  EXPECT_NE(second->output().find("8 scans pending from an earlier run"), std::string::npos)
      << second->output();
  expect_map(stats(), expected, true);
  master->signal(SIGINT);
  ASSERT_EQ(master->wait_for(seconds(15)), std::optional<int>(0)) << master->output();
  expect_store_holds_each_once(path("m.db"), expected);
}

// The robot dies (kill -9) mid-replay while another keeps sending. Restarted with the same
// outbox, it sends what it left pending first; the replay gives the acknowledged scans again
// and the master answers "already stored".
TEST_F(Faults, ASlaveKilledMidRunAndRestartedLosesNoScanAndStoresNoneTwice) {
  const FaultFree expected = fault_free({"rosi-1", "rosi-2"});
  auto master = start_master(path("m.db"), {"--no-registration"});
  auto other = start_slave("rosi-2", "1", {"--exit-when-done", "--rate", "3"});
  auto first = start_slave("rosi-1", "1", {"--exit-when-done", "--rate", "4"});
  int stored_before = 0;
  for (const auto deadline = Steady::now() + seconds(60); Steady::now() < deadline;) {
    const json s = stats(false);
    stored_before = s.is_null() ? 0 : s["scans_per_robot"].value("rosi-1", 0);
    if (stored_before >= 3) break;
    std::this_thread::sleep_for(milliseconds(50));
  }
  first->signal(SIGKILL);
  ASSERT_EQ(first->wait_for(seconds(10)), std::optional<int>(128 + SIGKILL));
  ASSERT_GE(stored_before, 3) << first->output();
  ASSERT_LT(stored_before, 8) << "the replay finished before it could be killed";

  auto second = start_slave("rosi-1", "2", {"--exit-when-done"});
  ASSERT_EQ(finish(*second), 0) << second->output() << "\n--- master ---\n" << master->output();
  ASSERT_EQ(finish(*other), 0) << other->output();
  const json r = report("rosi-1", "2");
  std::printf("[ measured ] killed after %d of 8 scans stored; restarted slave: %s\n",
              stored_before, r.dump().c_str());
  // Every scan of the log answered in the second run: the ones left pending (restored) and
  // the ones the replay gave again, of which at least those stored before the kill were
  // already stored.
  EXPECT_EQ(r["stored"].get<int>() + r["already_stored"].get<int>(), 8) << r;
  EXPECT_GE(r["already_stored"].get<int>(), stored_before) << r;
  EXPECT_EQ(r["pending"], 0) << r;
  EXPECT_EQ(r["rejected"], 0) << r;
  EXPECT_EQ(report("rosi-2", "1")["stored"], 7);
  expect_map(stats(), expected, true);
  master->signal(SIGINT);
  ASSERT_EQ(master->wait_for(seconds(15)), std::optional<int>(0)) << master->output();
  expect_store_holds_each_once(path("m.db"), expected);
}

// The master's store on a small file system (tmpfs) that a ballast file then fills: SQLite
// gets ENOSPC and reports SQLITE_FULL, as on a full disk. The master stops acknowledging, says
// why, keeps answering queries, and stores everything once the ballast is deleted. Registration
// is on (the default): the master's pose writes meet the full disk too.
TEST_F(Faults, AFullMasterStoreHoldsTheAcknowledgementsNotTheQueriesAndResumesWhenSpaceReturns) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs for the store needs root";
  const std::string disk = path("disk");
  fs::create_directories(disk);
  if (mount("tmpfs", disk.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=24m,mode=0755") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs at " << disk << ": " << std::strerror(errno);
  mounted_ = disk;
  const FaultFree expected = fault_free({"rosi-1", "rosi-2"});
  const std::string store = disk + "/m.db";
  auto master = start_master(store);
  {
    auto slave = start_slave("rosi-1", "1", {"--exit-when-done"});
    ASSERT_EQ(finish(*slave), 0) << slave->output() << "\n--- master ---\n" << master->output();
  }
  // The write-ahead log keeps its file's blocks and is written again from its start once
  // checkpointed, so a full disk would take scans into it until they outgrow it: truncate it
  // first (from a connection of the test's own, the way an outside fault is made), so the
  // next commit needs new blocks.
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(store.c_str(), &db), SQLITE_OK);
    sqlite3_busy_timeout(db, 5000);
    const int rc =
        sqlite3_wal_checkpoint_v2(db, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
    sqlite3_close(db);
    ASSERT_EQ(rc, SQLITE_OK) << "truncating the store's log";
  }
  // Fill the file system to the last byte.
  std::uint64_t ballast_bytes = 0;
  {
    std::FILE* f = std::fopen((disk + "/ballast").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::setvbuf(f, nullptr, _IONBF, 0);
    const std::vector<char> chunk(64 * 1024, 'b');
    for (std::size_t n = chunk.size(); n >= 1; n /= 2)
      while (std::fwrite(chunk.data(), 1, n, f) == n) ballast_bytes += n;
    std::fclose(f);
  }
  std::printf("[ measured ] ballast of %.1f MiB fills the store's file system\n",
              ballast_bytes / 1048576.0);

  auto slave = start_slave("rosi-2", "1", {"--exit-when-done"});
  ASSERT_TRUE(master->wait_for_output("scan store full", seconds(30)))
      << master->output() << "\n--- slave ---\n"
      << slave->output();
  // Refusing for a while: queries answered, nothing more stored, nothing acknowledged.
  for (int i = 0; i < 3; ++i) {
    const json s = stats();
    ASSERT_FALSE(s.is_null()) << "stats unanswered while the store is full\n" << master->output();
    EXPECT_EQ(s["scans"], 8) << s.dump();
    EXPECT_EQ(s["node"]["store_writable"], false) << s["node"].dump();
    EXPECT_GT(s["node"]["store_failures"].get<int>(), 0) << s["node"].dump();
    std::this_thread::sleep_for(milliseconds(500));
  }
  EXPECT_TRUE(slave->running()) << slave->output();
  EXPECT_TRUE(master->running()) << master->output();

  fs::remove(disk + "/ballast");
  ASSERT_EQ(finish(*slave), 0) << slave->output() << "\n--- master ---\n" << master->output();
  EXPECT_NE(master->output().find("scan store accepts writes again"), std::string::npos)
      << master->output();
  const json r = report("rosi-2", "1");
  std::printf("[ measured ] slave across the full store: %s\n", r.dump().c_str());
  EXPECT_EQ(r["stored"].get<int>() + r["already_stored"].get<int>(), 7) << r;
  EXPECT_EQ(r["pending"], 0) << r;
  const json s = stats();
  expect_map(s, expected, false);
  EXPECT_EQ(s["node"]["store_writable"], true);
  master->signal(SIGINT);
  ASSERT_EQ(master->wait_for(seconds(15)), std::optional<int>(0)) << master->output();
  expect_store_holds_each_once(store, expected);
}

// 5 % of every datagram of the master and the slaves dropped (tests/integration/
// lossy-loopback.xml), scans in ~15 datagrams each: Cyclone repairs what reliability covers,
// the slaves' resend timer (2 s here) what it does not (an ack written before its reader
// matched).
TEST_F(Faults, FivePercentPacketLossLosesNoScanAndStoresNoneTwice) {
  const FaultFree expected = fault_free({"rosi-1", "rosi-2"});
  auto master = start_master(path("m.db"), {"--no-registration"}, true);
  std::vector<std::unique_ptr<ChildProcess>> slaves;
  for (const std::string robot : {"rosi-1", "rosi-2"})
    slaves.push_back(start_slave(robot, "1", {"--exit-when-done", "--resend-after", "2"}, true));
  std::uint64_t repaired = 0, resends = 0, already = 0;
  for (std::size_t i = 0; i < slaves.size(); ++i) {
    const std::string robot = i == 0 ? "rosi-1" : "rosi-2";
    ASSERT_EQ(finish(*slaves[i]), 0) << slaves[i]->output() << "\n--- master ---\n"
                                     << master->output();
    const json r = report(robot, "1");
    std::printf("[ measured ] 5%% loss, %s: %s\n", robot.c_str(), r.dump().c_str());
    EXPECT_EQ(r["stored"].get<std::size_t>() + r["already_stored"].get<std::size_t>(),
              robot == "rosi-1" ? 8u : 7u)
        << r;
    EXPECT_EQ(r["pending"], 0) << r;
    repaired += r["retransmitted_bytes"].get<std::uint64_t>();
    resends += r["resends"].get<std::uint64_t>();
    already += r["already_stored"].get<std::uint64_t>();
  }
  std::printf(
      "[ measured ] 5%% loss: %llu bytes repaired by Cyclone, %llu scans resent, %llu "
      "answered already stored\n",
      static_cast<unsigned long long>(repaired), static_cast<unsigned long long>(resends),
      static_cast<unsigned long long>(already));
  // The loss was in effect: some of the scans' datagrams had to be sent again.
  EXPECT_GT(repaired, 0u);
  expect_map(stats(), expected, true);
  master->signal(SIGINT);
  ASSERT_EQ(master->wait_for(seconds(15)), std::optional<int>(0)) << master->output();
  expect_store_holds_each_once(path("m.db"), expected);
}

// The master on one host, rosi-1 and rosi-2 on another (network namespaces joined by a veth
// pair, the shipped LAN profile), the link between them down for 10 s while the slaves are
// sending (paced at one scan a second: each has taken a scan or two when the link goes down,
// and takes the rest while it is down). Nothing reaches the master meanwhile; the slaves keep
// their scans in their outboxes and send them again (resend timer 2 s here); once the link is
// up every scan is stored once and the map is the fault-free one. Queries on the master's own
// host are answered throughout. "Recovered": every scan stored, measured from the link coming
// up (stats polled, each query ~0.4 s).
TEST_F(Faults, ATenSecondNetworkPartitionLosesNoScanAndStoresNoneTwice) {
  if (!on_two_hosts())
    GTEST_SKIP() << "network namespaces cannot be made here (needs root and ip netns): "
                 << hosts_->error();
  const FaultFree expected = fault_free({"rosi-1", "rosi-2"});
  auto master = start_master(path("m.db"), {"--no-registration"});
  std::map<std::string, std::unique_ptr<ChildProcess>> slaves;
  for (const std::string robot : {"rosi-1", "rosi-2"})
    slaves[robot] =
        start_slave(robot, "1", {"--exit-when-done", "--rate", "1", "--resend-after", "2"});
  const auto stored_of = [](const json& s, const std::string& robot) {
    return s.is_null() ? 0 : s["scans_per_robot"].value(robot, 0);
  };
  bool both_sending = false;
  for (const auto deadline = Steady::now() + seconds(20);
       !both_sending && Steady::now() < deadline;) {
    const json s = stats();
    both_sending = stored_of(s, "rosi-1") >= 1 && stored_of(s, "rosi-2") >= 1;
  }
  ASSERT_TRUE(both_sending) << master->output();

  ASSERT_TRUE(hosts_->set_link(false, false)) << hosts_->error();  // the slaves' end
  const auto down_at = Steady::now();
  const json at_down = stats();
  ASSERT_FALSE(at_down.is_null()) << "stats unanswered on the master's host\n" << master->output();
  json during;
  while (Steady::now() < down_at + seconds(10)) {
    during = stats();
    ASSERT_FALSE(during.is_null()) << "stats unanswered during the partition";
    std::this_thread::sleep_for(milliseconds(500));
  }
  for (auto& [robot, slave] : slaves) ASSERT_TRUE(slave->running()) << robot << slave->output();
  ASSERT_TRUE(hosts_->set_link(false, true)) << hosts_->error();
  const auto up_at = Steady::now();
  // Nothing crossed the partition, and it came before the end of either replay.
  EXPECT_EQ(during["scans"], at_down["scans"]) << during.dump();
  EXPECT_LT(stored_of(during, "rosi-1"), 8);
  EXPECT_LT(stored_of(during, "rosi-2"), 7);

  double recovered_s = -1;
  for (const auto deadline = up_at + seconds(40); Steady::now() < deadline;) {
    const json s = stats();
    if (!s.is_null() && s["scans"] == expected.scans.size()) {
      recovered_s = std::chrono::duration<double>(Steady::now() - up_at).count();
      break;
    }
    std::this_thread::sleep_for(milliseconds(200));
  }
  std::uint64_t stored = 0, resends = 0, already = 0;
  for (auto& [robot, slave] : slaves) {
    ASSERT_EQ(finish(*slave, seconds(40)), 0) << slave->output() << "\n--- master ---\n"
                                              << master->output();
    const json r = report(robot, "1");
    std::printf("[ measured ] 10 s partition, %s: %s\n", robot.c_str(), r.dump().c_str());
    EXPECT_EQ(r["stored"].get<std::size_t>() + r["already_stored"].get<std::size_t>(),
              robot == "rosi-1" ? 8u : 7u)
        << r;
    EXPECT_EQ(r["pending"], 0) << r;
    EXPECT_EQ(r["rejected"], 0) << r;
    stored += r["stored"].get<std::uint64_t>();
    resends += r["resends"].get<std::uint64_t>();
    already += r["already_stored"].get<std::uint64_t>();
  }
  std::printf(
      "[ measured ] 10 s partition: %d scans stored before it, %llu stored in all, %llu resent, "
      "%llu answered already stored; every scan stored %.1f s after the link came up\n",
      at_down["scans"].get<int>(), static_cast<unsigned long long>(stored),
      static_cast<unsigned long long>(resends), static_cast<unsigned long long>(already),
      recovered_s);
  EXPECT_GE(recovered_s, 0) << "not every scan stored within 40 s of the link coming up";
  // The scans taken during the partition waited their resend interval for an ack in vain.
  EXPECT_GT(resends, 0u);
  expect_map(stats(), expected, true);
  master->signal(SIGINT);
  ASSERT_EQ(master->wait_for(seconds(15)), std::optional<int>(0)) << master->output();
  expect_store_holds_each_once(path("m.db"), expected);
}

// The master's store on an ext4 file system that a disk error (the kernel's errors=remount-ro,
// triggered) turns read-only while the master runs and a slave sends. The master stops
// acknowledging, says why in its log and in stats (store_writable false, store_failures), keeps
// answering queries; once the file system is checked and mounted again it opens its store
// again, on a new connection (the old one's files are on the failed mount), and stores the
// held scans and the rest exactly once; a mesh export then reads every scan.
TEST_F(Faults, AMasterStoreTurnedReadOnlyHoldsTheAcknowledgementsAndResumesOnceMountedAgain) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting an ext4 image for the store needs root";
  const std::string disk_dir = path("disk");
  Ext4Disk disk(path("disk.img"), disk_dir, path("disk.log"));
  if (!disk.ok()) GTEST_SKIP() << "cannot mount an ext4 image (loop devices?): " << disk.error();
  mounted_ = disk_dir;
  const FaultFree expected = fault_free({"rosi-1", "rosi-2"});
  const std::string store = disk_dir + "/m.db";
  auto master = start_master(store, {"--no-registration"});
  {
    auto slave = start_slave("rosi-1", "1", {"--exit-when-done"});
    ASSERT_EQ(finish(*slave), 0) << slave->output() << "\n--- master ---\n" << master->output();
  }
  // A mesh export (on the export thread's own store connection, also on this mount).
  EXPECT_EQ(query({"export", "--mesh", "--out", path("before.ply")})["scans"], 8);
  ASSERT_TRUE(disk.trigger_error()) << disk.error();
  const auto read_only_at = Steady::now();
  auto slave = start_slave("rosi-2", "1", {"--exit-when-done"});
  ASSERT_TRUE(master->wait_for_output("scan store read-only", seconds(30)))
      << master->output() << "\n--- slave ---\n"
      << slave->output();
  // Refusing for a while: queries answered, nothing more stored, nothing acknowledged.
  for (int i = 0; i < 3; ++i) {
    const json s = stats();
    ASSERT_FALSE(s.is_null()) << "stats unanswered while the store is read-only\n"
                              << master->output();
    EXPECT_EQ(s["scans"], 8) << s.dump();
    EXPECT_EQ(s["node"]["store_writable"], false) << s["node"].dump();
    EXPECT_GT(s["node"]["store_failures"].get<int>(), 0) << s["node"].dump();
    std::this_thread::sleep_for(milliseconds(500));
  }
  EXPECT_TRUE(slave->running()) << slave->output();
  EXPECT_TRUE(master->running()) << master->output();
  const double read_only_s = std::chrono::duration<double>(Steady::now() - read_only_at).count();

  ASSERT_TRUE(disk.remount()) << disk.error();
  const auto writable_at = Steady::now();
  ASSERT_EQ(finish(*slave, seconds(30)), 0) << slave->output() << "\n--- master ---\n"
                                            << master->output();
  const double resumed_s = std::chrono::duration<double>(Steady::now() - writable_at).count();
  EXPECT_NE(master->output().find("scan store accepts writes again"), std::string::npos)
      << master->output();
  EXPECT_NE(master->output().find("on a new connection"), std::string::npos) << master->output();
  const json r = report("rosi-2", "1");
  const json s = stats();
  std::printf(
      "[ measured ] store read-only for %.1f s (%d batches refused); the slave done %.1f s "
      "after the file system was mounted again: %s\n",
      read_only_s, s.is_null() ? -1 : s["node"]["store_failures"].get<int>(), resumed_s,
      r.dump().c_str());
  EXPECT_EQ(r["stored"].get<int>() + r["already_stored"].get<int>(), 7) << r;
  EXPECT_EQ(r["pending"], 0) << r;
  EXPECT_EQ(r["rejected"], 0) << r;
  expect_map(s, expected, true);
  EXPECT_EQ(s["node"]["store_writable"], true);
  // The export thread reads the store as it is now, not its old connection's last view.
  EXPECT_EQ(query({"export", "--mesh", "--out", path("after.ply")})["scans"], 15);
  master->signal(SIGINT);
  ASSERT_EQ(master->wait_for(seconds(15)), std::optional<int>(0)) << master->output();
  expect_store_holds_each_once(store, expected);
}

}  // namespace faults_test
}  // namespace comap::testing_support
