#include "scan_ingest.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/map_points.h"
#include "support/scratch_dir.h"

namespace comap::scan {
void PrintTo(AckStatus status, std::ostream* os) { *os << ack_status_name(status); }
}  // namespace comap::scan

namespace comap::master {
namespace scan_ingest_test {

namespace fs = std::filesystem;

// A small valid scan (8 x 16 returns 2 m away) of robot `robot`; its payload is its robot id
// and seq, which decode() turns back into the same scan.
scan::ScanRecord make_record(const std::string& robot, std::uint32_t seq) {
  scan::ScanRecord record;
  record.robot_id = robot;
  record.seq = seq;
  record.stamp = from_nanoseconds(1'700'000'000'000'000'000 + seq * 6'000'000'000LL);
  record.image.rows = 8;
  record.image.cols = 16;
  for (int c = 0; c < record.image.cols; ++c) record.image.beam_angles.push_back(0.05f * c);
  for (int r = 0; r < record.image.rows; ++r) record.image.row_angles.push_back(0.1f * r);
  record.image.ranges.assign(8 * 16, 2.0f + 0.1f * static_cast<float>(seq));
  scan::Feature door;
  door.feature_class = "door";
  for (auto& corner : door.corners) corner = door.centre;
  record.features.push_back(door);
  return record;
}

IncomingScan incoming(const scan::ScanRecord& record) {
  std::vector<std::uint8_t> payload(record.robot_id.begin(), record.robot_id.end());
  payload.push_back(static_cast<std::uint8_t>(record.seq));
  return IncomingScan{record, payload, std::nullopt};
}

// The scan a payload of incoming() stands for (only scans of make_record are stored here).
scan::ScanRecord decode(const std::vector<std::uint8_t>& payload) {
  if (payload.size() < 2) throw std::runtime_error("unknown payload");
  return make_record(std::string(payload.begin(), payload.end() - 1), payload.back());
}

scan::ScanRecord with_nan_range(scan::ScanRecord record) {
  record.image.ranges[3] = std::numeric_limits<float>::quiet_NaN();
  return record;
}

class ScanIngestTest : public testing::Test {
 protected:
  std::string path() const { return (scratch_.path() / "scans.db").string(); }

  // Runs sql on a second connection to the store's file (the way an outside fault is made).
  void exec_on_second_connection(const std::string& sql) const {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path().c_str(), &db), SQLITE_OK);
    char* message = nullptr;
    const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
    const std::string text = message ? message : "";
    sqlite3_free(message);
    sqlite3_close(db);
    ASSERT_EQ(rc, SQLITE_OK) << text;
  }

  // Removed after the test unless it failed (kept for the post-mortem).
  testing_support::ScratchDir scratch_{"scan-ingest"};
};

std::vector<scan::AckStatus> statuses(const std::vector<IngestOutcome>& outcomes) {
  std::vector<scan::AckStatus> out;
  for (const auto& o : outcomes) out.push_back(o.status);
  return out;
}

using scan::AckStatus;

TEST_F(ScanIngestTest, StoresAndFusesValidScansAndRejectsInvalidOnes) {
  ScanStore store(path());
  map::VoxelMap map(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, map, decode);
  const auto outcomes = ingest.ingest({incoming(make_record("slave_1", 1)),
                                       incoming(with_nan_range(make_record("slave_1", 2))),
                                       incoming(make_record("slave_2", 1))});
  ASSERT_EQ(outcomes.size(), 3u);
  EXPECT_EQ(statuses(outcomes),
            (std::vector<AckStatus>{AckStatus::stored, AckStatus::rejected, AckStatus::stored}));
  EXPECT_EQ(outcomes[1].robot_id, "slave_1");
  EXPECT_EQ(outcomes[1].seq, 2u);
  EXPECT_EQ(outcomes[1].reason, "non_finite");
  EXPECT_NE(outcomes[1].detail.find("range[3] = nan"), std::string::npos) << outcomes[1].detail;
  EXPECT_TRUE(outcomes[0].reason.empty());
  EXPECT_TRUE(outcomes[0].detail.empty());

  EXPECT_EQ(store.size(), 2u);
  EXPECT_FALSE(store.contains("slave_1", 2));
  EXPECT_EQ(store.rejections(), (std::map<std::string, std::uint64_t>{{"non_finite", 1}}));
  EXPECT_EQ(ingest.scans_fused(), 2u);
  EXPECT_EQ(ingest.scans_per_robot(),
            (std::map<std::string, std::uint64_t>{{"slave_1", 1}, {"slave_2", 1}}));
  EXPECT_EQ(ingest.features_per_class(), (std::map<std::string, std::uint64_t>{{"door", 2}}));
  EXPECT_FALSE(map.empty());
}

TEST_F(ScanIngestTest, ARepeatedScanIsADuplicateAndIsNotFusedTwice) {
  ScanStore store(path());
  map::VoxelMap map(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, map, decode);
  const auto record = make_record("slave_1", 7);
  EXPECT_EQ(statuses(ingest.ingest({incoming(record)})),
            (std::vector<AckStatus>{AckStatus::stored}));
  const std::uint64_t points = map.points_inserted();
  // Again alone, and twice within one batch.
  EXPECT_EQ(statuses(ingest.ingest({incoming(record)})),
            (std::vector<AckStatus>{AckStatus::duplicate}));
  EXPECT_EQ(statuses(ingest.ingest(
                {incoming(make_record("slave_1", 8)), incoming(make_record("slave_1", 8))})),
            (std::vector<AckStatus>{AckStatus::stored, AckStatus::duplicate}));
  EXPECT_EQ(ingest.scans_fused(), 2u);
  EXPECT_EQ(store.size(), 2u);
  EXPECT_GT(map.points_inserted(), points);
  EXPECT_TRUE(store.rejections().empty());
}

TEST_F(ScanIngestTest, AnEmptyBatchAndAnAllRejectedBatchStoreNothing) {
  ScanStore store(path());
  map::VoxelMap map(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, map, decode);
  EXPECT_TRUE(ingest.ingest({}).empty());
  auto bad_id = make_record("slave 1", 1);
  const auto outcomes = ingest.ingest({incoming(bad_id)});
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].status, AckStatus::rejected);
  EXPECT_EQ(outcomes[0].reason, "unknown_robot");
  EXPECT_EQ(store.size(), 0u);
  EXPECT_EQ(store.rejections(), (std::map<std::string, std::uint64_t>{{"unknown_robot", 1}}));
  EXPECT_EQ(ingest.scans_fused(), 0u);
  EXPECT_TRUE(map.empty());
}

// store() is what an acknowledgement waits for: the batch is durable, nothing is fused yet,
// and the scans to fuse come back in the order they were taken (stamps), not the order they
// came in. fuse_stored() then reads each back on the mapping connection and fuses it.
TEST_F(ScanIngestTest, StoringAcknowledgesBeforeFusingAndFusesInTheOrderTaken) {
  ScanStore store(path()), mapping_store(path());
  map::VoxelMap map(0.05);
  ScanIngest ingest(store, mapping_store, ValidationLimits{}, map, decode);
  const ScanIngest::Stored stored =
      ingest.store({incoming(make_record("slave_2", 3)), incoming(make_record("slave_1", 1)),
                    incoming(with_nan_range(make_record("slave_1", 2)))},
                   {30, 10, 20});
  EXPECT_EQ(statuses(stored.outcomes),
            (std::vector<AckStatus>{AckStatus::stored, AckStatus::stored, AckStatus::rejected}));
  EXPECT_EQ(store.size(), 2u);
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(ingest.scans_fused(), 0u);
  ASSERT_EQ(stored.to_fuse.size(), 2u);
  EXPECT_EQ(stored.to_fuse[0].robot_id, "slave_1");
  EXPECT_EQ(stored.to_fuse[0].seq, 1u);
  EXPECT_EQ(stored.to_fuse[0].published_ns, 10);
  EXPECT_EQ(stored.to_fuse[1].robot_id, "slave_2");
  EXPECT_EQ(stored.to_fuse[1].published_ns, 30);

  for (const ScanToFuse& scan : stored.to_fuse) ingest.fuse_stored(scan);
  EXPECT_EQ(ingest.scans_fused(), 2u);
  map::VoxelMap expected(0.05);
  for (const auto& r : {make_record("slave_1", 1), make_record("slave_2", 3)})
    expected.insert(map::scan_points(r.image), r.T_world_sensor());
  EXPECT_EQ(testing_support::sorted_points(map), testing_support::sorted_points(expected));

  // A key that is not stored is refused with the store's error, and nothing changes.
  EXPECT_THROW(ingest.fuse_stored({"slave_3", 9, 0}), StoreError);
  EXPECT_EQ(ingest.scans_fused(), 2u);
  // Stored again: a duplicate, nothing to fuse.
  const auto again = ingest.store({incoming(make_record("slave_1", 1))});
  EXPECT_EQ(statuses(again.outcomes), std::vector<AckStatus>{AckStatus::duplicate});
  EXPECT_TRUE(again.to_fuse.empty());
}

TEST_F(ScanIngestTest, ReloadReFusesTheStoredScansIntoTheSameMap) {
  std::vector<scan::ScanRecord> records = {make_record("slave_1", 1), make_record("slave_2", 2),
                                           make_record("slave_1", 3)};
  map::VoxelMap first(0.05);
  {
    ScanStore store(path());
    ScanIngest ingest(store, store, ValidationLimits{}, first, decode);
    std::vector<IncomingScan> batch;
    for (const auto& r : records) batch.push_back(incoming(r));
    batch.push_back(incoming(with_nan_range(make_record("slave_2", 4))));
    ingest.ingest(std::move(batch));
  }
  ScanStore store(path());
  map::VoxelMap again(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, again, decode);
  EXPECT_EQ(ingest.reload(), 3u);
  EXPECT_EQ(ingest.scans_fused(), 3u);
  EXPECT_EQ(ingest.scans_per_robot(),
            (std::map<std::string, std::uint64_t>{{"slave_1", 2}, {"slave_2", 1}}));
  EXPECT_EQ(again.size(), first.size());
  EXPECT_EQ(again.points_inserted(), first.points_inserted());
  // Reloading does not count the rejections again.
  EXPECT_EQ(store.rejections(), (std::map<std::string, std::uint64_t>{{"non_finite", 1}}));
}

using testing_support::sorted_points;

// With registration, each scan's fused pose is stored; a restarted master fuses every scan
// at its stored pose (not at the pose its slave sent) and answers the same map.
TEST_F(ScanIngestTest, WithRegistrationARestartFusesEachScanAtItsStoredPose) {
  std::vector<scan::ScanRecord> records = {make_record("slave_1", 1), make_record("slave_2", 2),
                                           make_record("slave_1", 3)};
  map::VoxelMap first(0.05);
  {
    ScanStore store(path());
    ScanIngest ingest(store, store, ValidationLimits{}, first, decode, ScanMapperOptions{});
    std::vector<IncomingScan> batch;
    for (const auto& r : records) batch.push_back(incoming(r));
    ingest.ingest(std::move(batch));
    EXPECT_EQ(store.poses().size(), 3u);
    EXPECT_EQ(ingest.corrections().size(), 2u);
  }
  {
    ScanStore store(path());
    map::VoxelMap again(0.05);
    ScanIngest ingest(store, store, ValidationLimits{}, again, decode, ScanMapperOptions{});
    EXPECT_EQ(ingest.reload(), 3u);
    EXPECT_EQ(ingest.mapping_counters().restored, 3u);
    EXPECT_EQ(sorted_points(again), sorted_points(first));
  }
  // A stored pose 1 m along x for scan 1: the restarted master fuses it there.
  ScanStore store(path());
  StoredPose moved{"slave_1", 1, Eigen::Isometry3d(Eigen::Translation3d(1.0, 0, 0))};
  store.put_poses({moved});
  map::VoxelMap shifted(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, shifted, decode, ScanMapperOptions{});
  ingest.reload();
  map::VoxelMap expected(0.05);
  for (const auto& r : records)
    expected.insert(map::scan_points(r.image),
                    (r.seq == 1 ? moved.T_world_robot : r.T_world_robot) * r.T_robot_sensor);
  EXPECT_EQ(sorted_points(shifted), sorted_points(expected));
  EXPECT_NEAR(ingest.corrections().at("slave_1").max_translation, 1.0, 1e-9);
}

// A feature class that is not UTF-8 is refused at the door: before, the scan was fused and
// its class became a key of features_per_class, which the master's JSON stats dump then
// failed on at every request.
TEST_F(ScanIngestTest, AFeatureClassThatIsNotUtf8IsRejectedAndTheStatsStayJson) {
  ScanStore store(path());
  map::VoxelMap map(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, map, decode);
  auto record = make_record("slave_1", 1);
  record.features[0].feature_class = "door\xC3";
  const auto outcomes = ingest.ingest({incoming(record), incoming(make_record("slave_1", 2))});
  EXPECT_EQ(statuses(outcomes), (std::vector<AckStatus>{AckStatus::rejected, AckStatus::stored}));
  EXPECT_EQ(outcomes[0].reason, "bad_text");
  EXPECT_EQ(ingest.features_per_class(), (std::map<std::string, std::uint64_t>{{"door", 1}}));
  nlohmann::json stats;
  stats["scan_features_per_class"] = ingest.features_per_class();
  EXPECT_NO_THROW(stats.dump());
}

// The rejection counters are written in the batch's own transaction: when counting fails,
// nothing of the batch is stored, so the retry stores, acknowledges and fuses the valid scan
// and counts the rejection once (before, the retry found it already stored -- a duplicate
// that nothing would fuse until a restart).
TEST_F(ScanIngestTest, AFailureToCountRejectionsStoresNothingAndTheRetryFusesOnce) {
  ScanStore store(path());
  map::VoxelMap map(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, map, decode);
  const std::vector<IncomingScan> batch = {incoming(make_record("slave_1", 1)),
                                           incoming(with_nan_range(make_record("slave_1", 2)))};
  // The counter is an UPSERT: fail both its insert and its update.
  exec_on_second_connection(
      "CREATE TRIGGER fail_insert BEFORE INSERT ON rejections "
      "BEGIN SELECT RAISE(ABORT, 'injected'); END;"
      "CREATE TRIGGER fail_update BEFORE UPDATE ON rejections "
      "BEGIN SELECT RAISE(ABORT, 'injected'); END;");
  EXPECT_THROW(ingest.ingest(batch), StoreError);
  EXPECT_EQ(store.size(), 0u);
  EXPECT_EQ(ingest.scans_fused(), 0u);
  EXPECT_TRUE(map.empty());

  exec_on_second_connection("DROP TRIGGER fail_insert; DROP TRIGGER fail_update;");
  const auto outcomes = ingest.ingest(batch);
  EXPECT_EQ(statuses(outcomes), (std::vector<AckStatus>{AckStatus::stored, AckStatus::rejected}));
  EXPECT_FALSE(map.empty());
  EXPECT_EQ(ingest.scans_fused(), 1u);
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(store.rejections(), (std::map<std::string, std::uint64_t>{{"non_finite", 1}}));
}

// A fused pose the store refuses (a trigger here; a full disk in the field) fails neither the
// batch nor the rest of its fusion: before, the first refusal threw out of ingest() with the
// batch stored, so its retry found the scans already stored and the rest of the batch was never
// fused (until a restart). The poses are written with the next scan's once the store takes them.
TEST_F(ScanIngestTest, APoseTheStoreRefusesLeavesTheBatchFusedAndIsWrittenWithTheNext) {
  const std::vector<scan::ScanRecord> records = {
      make_record("slave_1", 1), make_record("slave_2", 2), make_record("slave_1", 3),
      make_record("slave_2", 4)};
  ScanStore store(path());
  map::VoxelMap map(0.05);
  ScanIngest ingest(store, store, ValidationLimits{}, map, decode, ScanMapperOptions{});
  exec_on_second_connection(
      "CREATE TRIGGER fail_pose BEFORE INSERT ON scan_poses "
      "BEGIN SELECT RAISE(ABORT, 'injected'); END;");
  const auto outcomes =
      ingest.ingest({incoming(records[0]), incoming(records[1]), incoming(records[2])});
  EXPECT_EQ(statuses(outcomes), std::vector<AckStatus>(3, AckStatus::stored));
  EXPECT_EQ(ingest.scans_fused(), 3u);
  EXPECT_EQ(store.size(), 3u);
  EXPECT_TRUE(store.poses().empty());
  EXPECT_GE(ingest.poses_unsaved(), 3u);

  exec_on_second_connection("DROP TRIGGER fail_pose;");
  EXPECT_EQ(statuses(ingest.ingest({incoming(records[3])})),
            std::vector<AckStatus>{AckStatus::stored});
  EXPECT_EQ(ingest.scans_fused(), 4u);
  EXPECT_EQ(ingest.poses_unsaved(), 0u);
  EXPECT_EQ(store.poses().size(), 4u);
}

}  // namespace scan_ingest_test
}  // namespace comap::master
