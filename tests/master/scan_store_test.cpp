#include "scan_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "support/scratch_dir.h"

namespace comap::master {
namespace scan_store_test {

namespace fs = std::filesystem;

class ScanStoreTest : public testing::Test {
 protected:
  std::string path(const std::string& name = "scans.db") const {
    return (scratch_.path() / name).string();
  }

  // Removed after the test unless it failed (kept for the post-mortem).
  testing_support::ScratchDir scratch_{"scan-store"};
};

StoredScan make_scan(const std::string& robot, std::uint32_t seq, std::size_t bytes = 64) {
  StoredScan scan;
  scan.robot_id = robot;
  scan.seq = seq;
  scan.stamp_ns = 1'700'000'000'000'000'000 + seq * 6'000'000'000LL;
  std::mt19937 rng(seq * 31 + static_cast<std::uint32_t>(robot.size()));
  scan.payload.resize(bytes);
  for (auto& b : scan.payload) b = static_cast<std::uint8_t>(rng());
  if (bytes > 0) scan.payload[0] = 0;  // embedded zeros survive
  return scan;
}

// Runs SQL on the file through a connection of its own, as another process would.
::testing::AssertionResult execute_sql(const std::string& file, const char* sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open(file.c_str(), &db) != SQLITE_OK) {
    sqlite3_close(db);
    return ::testing::AssertionFailure() << "cannot open " << file;
  }
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &message);
  const std::string why = message ? message : "";
  sqlite3_free(message);
  sqlite3_close(db);
  if (rc != SQLITE_OK) return ::testing::AssertionFailure() << sql << ": " << why;
  return ::testing::AssertionSuccess();
}

std::vector<StoredScan> read_all(ScanStore& store) {
  std::vector<StoredScan> out;
  store.for_each([&](const StoredScan& s) { out.push_back(s); });
  return out;
}

void expect_same(const StoredScan& a, const StoredScan& b) {
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.payload, b.payload);
}

TEST_F(ScanStoreTest, PutDuplicateAndReopenKeepEverythingInArrivalOrder) {
  // Arrival order deliberately differs from robot and seq order.
  const std::vector<StoredScan> arrivals = {make_scan("slave_b", 5), make_scan("slave_a", 1),
                                            make_scan("slave_b", 2), make_scan("slave_a", 0, 0)};
  {
    ScanStore store(path());
    EXPECT_EQ(store.size(), 0u);
    for (const auto& s : arrivals) EXPECT_EQ(store.put(s), scan::AckStatus::stored);
    // A duplicate with another payload never overwrites the stored one.
    StoredScan again = make_scan("slave_b", 5, 10);
    EXPECT_EQ(store.put(again), scan::AckStatus::duplicate);
    EXPECT_EQ(store.size(), arrivals.size());
    EXPECT_TRUE(store.contains("slave_b", 5));
    EXPECT_TRUE(store.contains("slave_a", 0));
    EXPECT_FALSE(store.contains("slave_a", 5));
    EXPECT_FALSE(store.contains("slave_c", 1));
  }
  ScanStore store(path());
  EXPECT_EQ(store.size(), arrivals.size());
  const auto stored = read_all(store);
  ASSERT_EQ(stored.size(), arrivals.size());
  for (std::size_t i = 0; i < stored.size(); ++i) expect_same(stored[i], arrivals[i]);
  EXPECT_TRUE(stored[3].payload.empty());
  EXPECT_EQ(store.robots(), (std::vector<std::string>{"slave_a", "slave_b"}));
  EXPECT_EQ(store.put(make_scan("slave_a", 1)), scan::AckStatus::duplicate);
  EXPECT_EQ(store.put(make_scan("slave_a", 2)), scan::AckStatus::stored);
  EXPECT_EQ(read_all(store).back().seq, 2u);
}

TEST_F(ScanStoreTest, BatchIsOneTransactionWithPerItemResults) {
  ScanStore store(path());
  ASSERT_EQ(store.put(make_scan("r1", 3)), scan::AckStatus::stored);
  std::vector<StoredScan> batch;
  for (std::uint32_t i = 0; i < 100; ++i) batch.push_back(make_scan(i % 2 ? "r1" : "r2", i));
  batch.push_back(make_scan("r2", 10));  // a repeat inside the batch
  const auto results = store.put_batch(batch);
  ASSERT_EQ(results.size(), batch.size());
  for (std::size_t i = 0; i < 100; ++i)
    EXPECT_EQ(results[i], i == 3 ? scan::AckStatus::duplicate : scan::AckStatus::stored) << i;
  EXPECT_EQ(results.back(), scan::AckStatus::duplicate);
  EXPECT_EQ(store.size(), 100u);
  EXPECT_TRUE(store.put_batch({}).empty());

  const auto stored = read_all(store);
  ASSERT_EQ(stored.size(), 100u);
  expect_same(stored[0], make_scan("r1", 3));
  for (std::size_t i = 1, j = 0; i < stored.size(); ++i, ++j) {
    if (j == 3) ++j;  // the duplicate was not stored again
    expect_same(stored[i], batch[j]);
  }
}

TEST_F(ScanStoreTest, AFailedBatchStoresNothingAndLosesNothing) {
  ScanStore store(path());
  ASSERT_EQ(store.put(make_scan("r1", 1)), scan::AckStatus::stored);
  // Failure injection from outside: a trigger that aborts the insert of seq 666.
  ASSERT_TRUE(execute_sql(path(),
                          "CREATE TRIGGER boom BEFORE INSERT ON scans WHEN NEW.seq = 666 "
                          "BEGIN SELECT RAISE(ABORT, 'injected failure'); END"));
  ScanStore reopened(path());  // the trigger is part of the schema the connection reads
  const std::vector<StoredScan> batch = {make_scan("r1", 2), make_scan("r1", 3),
                                         make_scan("r1", 666), make_scan("r1", 4)};
  try {
    reopened.put_batch(batch);
    FAIL() << "the batch should have failed";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("injected failure"), std::string::npos) << what;
    EXPECT_NE(what.find("(r1, 666)"), std::string::npos) << what;
    EXPECT_NE(what.find(path()), std::string::npos) << what;
  }
  EXPECT_EQ(reopened.size(), 1u);
  EXPECT_FALSE(reopened.contains("r1", 2));
  EXPECT_TRUE(reopened.contains("r1", 1));
  EXPECT_THROW(reopened.put(make_scan("r1", 666)), StoreError);
  // Still usable: the next batch goes through.
  const auto results = reopened.put_batch({make_scan("r1", 2), make_scan("r1", 3)});
  EXPECT_EQ(results,
            (std::vector<scan::AckStatus>{scan::AckStatus::stored, scan::AckStatus::stored}));
  EXPECT_EQ(reopened.size(), 3u);
}

// The store on a small tmpfs that a ballast file fills to the last byte (a real full disk:
// SQLite gets ENOSPC). A batch is refused whole, its cause says "full", and the same
// connection stores the same batch once the ballast is gone.
TEST_F(ScanStoreTest, AFullDiskRefusesABatchWholeAndTheSameStoreTakesItOnceSpaceReturns) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const fs::path disk = scratch_.path() / "disk";
  fs::create_directories(disk);
  if (mount("tmpfs", disk.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=4m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs at " << disk << ": " << std::strerror(errno);
  struct Unmount {
    std::string at;
    ~Unmount() { umount2(at.c_str(), MNT_DETACH); }
  } unmount{disk.string()};
  const std::string file = (disk / "scans.db").string();
  std::vector<StoredScan> batch;
  for (std::uint32_t seq = 1; seq <= 4; ++seq) batch.push_back(make_scan("r1", seq, 200'000));
  {
    ScanStore store(file);
    ASSERT_EQ(store.put(make_scan("r1", 0, 100'000)), scan::AckStatus::stored);
    {
      std::FILE* f = std::fopen((disk / "ballast").c_str(), "wb");
      ASSERT_NE(f, nullptr);
      std::setvbuf(f, nullptr, _IONBF, 0);
      const std::vector<char> chunk(64 * 1024, 'b');
      for (std::size_t n = chunk.size(); n >= 1; n /= 2)
        while (std::fwrite(chunk.data(), 1, n, f) == n) {
        }
      std::fclose(f);
    }
    try {
      store.put_batch(batch, {{"bad_size", 2}});
      FAIL() << "a batch stored on a full disk";
    } catch (const StoreError& e) {
      EXPECT_EQ(e.cause(), StoreError::Cause::full) << e.what();
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
    EXPECT_EQ(store.size(), 1u);
    EXPECT_TRUE(store.rejections().empty());
    fs::remove(disk / "ballast");
    EXPECT_EQ(store.put_batch(batch, {{"bad_size", 2}}),
              std::vector<scan::AckStatus>(4, scan::AckStatus::stored));
  }
  ScanStore reopened(file);
  ASSERT_EQ(reopened.size(), 5u);
  EXPECT_EQ(reopened.rejections()["bad_size"], 2u);
  for (const StoredScan& scan : batch) expect_same(*reopened.get("r1", scan.seq), scan);
}

// reopen() (what the master does after a refused batch, scan_store.h): a new connection on
// the same file takes the old one's place, and everything stored stays.
TEST_F(ScanStoreTest, ReopenPutsANewConnectionToTheSameStoreInPlace) {
  ScanStore store(path());
  ASSERT_EQ(store.put_batch({make_scan("r1", 1), make_scan("r2", 1)}, {{"bad_size", 1}}),
            std::vector<scan::AckStatus>(2, scan::AckStatus::stored));
  store.reopen();
  EXPECT_EQ(store.size(), 2u);
  EXPECT_EQ(store.put(make_scan("r1", 1)), scan::AckStatus::duplicate);
  EXPECT_EQ(store.put(make_scan("r1", 2)), scan::AckStatus::stored);
  EXPECT_EQ(store.rejections()["bad_size"], 1u);
  ScanStore other(path());
  EXPECT_EQ(other.size(), 3u);
  expect_same(*other.get("r1", 2), make_scan("r1", 2));
}

// What the path holds now is another store (files removed, a store made anew there): not
// taken, and the old connection goes on as it was.
TEST_F(ScanStoreTest, ReopenRefusesAnotherStoreAtThePathAndKeepsTheConnection) {
  ScanStore store(path());
  ASSERT_EQ(store.put(make_scan("r1", 1)), scan::AckStatus::stored);
  ASSERT_EQ(store.put(make_scan("r1", 2)), scan::AckStatus::stored);
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path() + suffix);
  {
    ScanStore elsewhere(path());
    ASSERT_EQ(elsewhere.put(make_scan("r9", 1)), scan::AckStatus::stored);
  }
  try {
    store.reopen();
    FAIL() << "another store taken for this one";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not the same store"), std::string::npos) << e.what();
  }
  EXPECT_EQ(store.size(), 2u);
  EXPECT_EQ(store.put(make_scan("r1", 3)), scan::AckStatus::stored);
  EXPECT_FALSE(store.contains("r9", 1));
}

// Nothing at the path (a file system not mounted yet): nothing is created there.
TEST_F(ScanStoreTest, ReopenCreatesNoStoreWhereThereIsNone) {
  ScanStore store(path());
  ASSERT_EQ(store.put(make_scan("r1", 1)), scan::AckStatus::stored);
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path() + suffix);
  EXPECT_THROW(store.reopen(), StoreError);
  EXPECT_FALSE(fs::exists(path()));
  EXPECT_EQ(store.size(), 1u);
}

TEST_F(ScanStoreTest, ABatchCountsItsRejectionsInItsOwnTransaction) {
  ScanStore store(path());
  const std::map<std::string, int> counts = {{"bad_size", 2}, {"non_finite", 1}};
  EXPECT_EQ(store.put_batch({make_scan("r1", 1), make_scan("r1", 1)}, counts),
            (std::vector<scan::AckStatus>{scan::AckStatus::stored, scan::AckStatus::duplicate}));
  // A batch of rejections only is counted too.
  EXPECT_TRUE(store.put_batch({}, {{"bad_size", 1}}).empty());
  EXPECT_EQ(store.rejections(),
            (std::map<std::string, std::uint64_t>{{"bad_size", 3}, {"non_finite", 1}}));
  // When counting fails, the batch's scans are not stored either.
  ASSERT_TRUE(execute_sql(path(),
                          "CREATE TRIGGER boom BEFORE UPDATE ON rejections "
                          "BEGIN SELECT RAISE(ABORT, 'injected failure'); END"));
  EXPECT_THROW(store.put_batch({make_scan("r1", 2)}, counts), StoreError);
  EXPECT_FALSE(store.contains("r1", 2));
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(store.rejections(),
            (std::map<std::string, std::uint64_t>{{"bad_size", 3}, {"non_finite", 1}}));
}

TEST_F(ScanStoreTest, RejectionCountersSurviveReopen) {
  {
    ScanStore store(path());
    EXPECT_TRUE(store.rejections().empty());
    store.count_rejection("bad_size");
    store.count_rejection("non_finite", 3);
    store.count_rejection("bad_size", 2);
    store.count_rejection("empty_scan", 0);  // nothing to count
  }
  ScanStore store(path());
  const std::map<std::string, std::uint64_t> expected = {{"bad_size", 3}, {"non_finite", 3}};
  EXPECT_EQ(store.rejections(), expected);
  EXPECT_EQ(store.size(), 0u);
}

TEST_F(ScanStoreTest, AFileThatIsNotAStoreIsAClearError) {
  const std::string text = path("notes.db");
  {
    std::ofstream out(text);
    for (int i = 0; i < 100; ++i) out << "this is not an SQLite database\n";
  }
  try {
    ScanStore store(text);
    FAIL() << "opened a text file";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(text), std::string::npos) << what;
    EXPECT_NE(what.find("not a comap scan store"), std::string::npos) << what;
  }

  const std::string foreign = path("foreign.db");
  ASSERT_TRUE(execute_sql(foreign, "CREATE TABLE t(x)"));
  try {
    ScanStore store(foreign);
    FAIL() << "opened a foreign database";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(foreign), std::string::npos) << what;
    EXPECT_NE(what.find("not a comap scan store"), std::string::npos) << what;
  }

  const std::string nowhere = (scratch_.path() / "missing" / "dir" / "scans.db").string();
  try {
    ScanStore store(nowhere);
    FAIL() << "opened a store in a missing directory";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(nowhere), std::string::npos) << e.what();
  }
}

Eigen::Isometry3d pose_at(double x, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, -2.0 * x, 0.25);
  return T;
}

TEST_F(ScanStoreTest, OptimizedPosesAreReplacedInPlaceAndSurviveReopen) {
  {
    ScanStore store(path());
    store.put_poses({{"b", 2, pose_at(1.0, 0.1)}, {"a", 7, pose_at(2.0, -0.2)}});
    store.put_poses({{"b", 2, pose_at(3.0, 0.3)}});  // the graph moved it again
  }
  ScanStore store(path());
  const auto poses = store.poses();
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].robot_id, "a");
  EXPECT_EQ(poses[0].seq, 7u);
  EXPECT_TRUE(poses[0].T_world_robot.isApprox(pose_at(2.0, -0.2), 1e-12));
  EXPECT_EQ(poses[1].robot_id, "b");
  EXPECT_TRUE(poses[1].T_world_robot.isApprox(pose_at(3.0, 0.3), 1e-12));
}

TEST_F(ScanStoreTest, AVersionOneStoreGainsThePoseTableAndKeepsItsScans) {
  {
    ScanStore store(path());
    store.put(make_scan("a", 1));
  }
  // What a version-1 build left behind.
  ASSERT_TRUE(execute_sql(path(),
                          "DROP TABLE scan_poses; UPDATE comap_meta SET value = '1' WHERE key = "
                          "'version'"));
  ScanStore store(path());
  ASSERT_EQ(read_all(store).size(), 1u);
  store.put_poses({{"a", 1, pose_at(1.0, 0.5)}});
  EXPECT_EQ(store.poses().size(), 1u);
}

TEST_F(ScanStoreTest, AStoreOfAnotherVersionIsAClearError) {
  { ScanStore store(path()); }
  ASSERT_TRUE(execute_sql(path(), "UPDATE comap_meta SET value = '9' WHERE key = 'version'"));
  try {
    ScanStore store(path());
    FAIL() << "opened a version-9 store";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 9"), std::string::npos) << e.what();
  }
}

TEST_F(ScanStoreTest, ACallbackThatThrowsLeavesTheStoreUsable) {
  ScanStore store(path());
  store.put_batch({make_scan("r", 1), make_scan("r", 2), make_scan("r", 3)});
  int seen = 0;
  EXPECT_THROW(store.for_each([&](const StoredScan&) {
    if (++seen == 2) throw std::runtime_error("stop");
  }),
               std::runtime_error);
  EXPECT_EQ(store.put(make_scan("r", 4)), scan::AckStatus::stored);
  EXPECT_EQ(read_all(store).size(), 4u);
}

TEST_F(ScanStoreTest, MovesKeepTheConnection) {
  ScanStore a(path());
  a.put(make_scan("r", 1));
  ScanStore b(std::move(a));
  EXPECT_TRUE(b.contains("r", 1));
  ScanStore c(path("other.db"));
  c = std::move(b);
  EXPECT_EQ(c.path(), path());
  EXPECT_EQ(c.size(), 1u);
}

TEST_F(ScanStoreTest, GroupCommitIngestsOverAHundredScansPerSecond) {
  // RoSi-sized payloads (48,000 uint16 ranges + intensities ~ 150 KB), batches of 20.
  ScanStore store(path());
  const int batches = 10, per_batch = 20;
  std::vector<std::vector<StoredScan>> all(batches);
  for (int b = 0; b < batches; ++b)
    for (int i = 0; i < per_batch; ++i)
      all[b].push_back(make_scan("slave_1", static_cast<std::uint32_t>(b * per_batch + i), 150000));
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& batch : all) store.put_batch(batch);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = batches * per_batch / seconds;
  RecordProperty("scans_per_second", std::to_string(rate));
  std::printf("group commit: %.0f scans/s (%d x %d x 150 KB)\n", rate, batches, per_batch);
  EXPECT_EQ(store.size(), static_cast<std::uint64_t>(batches * per_batch));
  EXPECT_GT(rate, 100.0);
}

}  // namespace scan_store_test
}  // namespace comap::master
