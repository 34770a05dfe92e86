#include "import_3dtk_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "feature_model.h"
#include "import_3dtk.h"
#include "random.h"
#include "replay_source.h"
#include "support/scratch_dir.h"

namespace comap::sim {
namespace import_3dtk_log_test {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

slave::ScanProcessor make_processor() {
  return slave::ScanProcessor(
      slave::load_feature_models(COMAP_SOURCE_ROOT "/slave/models/features.yaml"),
      slave::SlaveCamera::above_scanner());
}

class Import3dtkLog : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.emplace("3dtk");
    dir_ = scratch_->path();
    fs::create_directories(dir_ / "scans");
  }

  // A rotating-fan scan in 3DTK's format (left-handed, cm): `lines` lines of `beams` points
  // from theta = 0 to 180 deg about 3DTK's x axis, ranges 1.5..3.5 m from a seeded stream,
  // and its .pose (position cm, Euler deg).
  void write_scan(int number, int lines, int beams, std::uint64_t seed,
                  const Eigen::Vector3d& position_cm, const Eigen::Vector3d& euler_deg) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "scan%03d", number);
    std::ofstream points(dir_ / "scans" / (std::string(stem) + ".3d"));
    Rng rng(seed);
    for (int l = 0; l < lines; ++l)
      for (int b = 0; b < beams; ++b) {
        const double theta = b * 180.0 / beams * kDeg, phi = (40.0 + l * 2.0) * kDeg;
        const double r = 150.0 + 200.0 * rng.uniform();
        points << r * std::cos(theta) << ' ' << -r * std::sin(theta) * std::cos(phi) << ' '
               << r * std::sin(theta) * std::sin(phi) << '\n';
      }
    std::ofstream pose(dir_ / "scans" / (std::string(stem) + ".pose"));
    pose << position_cm.transpose() << '\n' << euler_deg.transpose() << '\n';
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::optional<testing_support::ScratchDir> scratch_;  // removed unless the test failed
  fs::path dir_;
};

TEST_F(Import3dtkLog, ASyntheticDirectoryBecomesAReplayableLog) {
  // Numbered out of order and with a gap: imported in number order, seq 0, 1, 2.
  write_scan(10, 30, 60, 3, {120.0, 0.0, 50.0}, {0.0, 30.0, 0.0});
  write_scan(2, 30, 60, 2, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  write_scan(3, 30, 60, 1, {-40.0, 10.0, 300.0}, {2.0, -15.0, 1.0});
  std::ofstream(dir_ / "scans" / "notes.txt") << "not a scan\n";
  auto processor = make_processor();
  Import3dtkLogOptions options;
  options.robot_id = "rosi-7";
  options.epoch_ns = 1'000'000'000;
  const auto imported = import_3dtk_log(path("scans"), path("out.mcap"), processor, options);
  ASSERT_EQ(imported.size(), 3u);
  EXPECT_NE(imported[0].source.find("scan002.3d"), std::string::npos);
  EXPECT_NE(imported[2].source.find("scan010.3d"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("out.mcap.partial")));

  dds::ScanLogReader reader(path("out.mcap"));
  std::uint32_t seq = 0;
  for (const std::string number : {"002", "003", "010"}) {
    SCOPED_TRACE(number);
    const auto sample = reader.next();
    ASSERT_TRUE(sample);
    const scan::ScanRecord record = dds::from_wire(*sample);
    EXPECT_EQ(record.robot_id, "rosi-7");
    EXPECT_EQ(record.seq, seq);
    EXPECT_EQ(to_nanoseconds(record.stamp), 1'000'000'000 + seq * 1'000'000'000LL);
    EXPECT_EQ(record.image.rows, 30);
    EXPECT_EQ(record.image.cols, 60);
    EXPECT_TRUE(record.mesh_recipe.has_value());
    // The pose is the .pose file's, converted as the importer converts it.
    const slave::Scan3dtk direct = slave::load_3dtk_scan(path("scans/scan" + number + ".3d"));
    ASSERT_TRUE(direct.T_world_robot_odometry.has_value());
    EXPECT_TRUE(record.T_world_robot.isApprox(*direct.T_world_robot_odometry, 1e-9));
    EXPECT_TRUE(record.T_robot_sensor.isApprox(direct.T_robot_sensor, 1e-9));
    ASSERT_EQ(record.image.ranges.size(), direct.image.ranges.size());
    for (std::size_t i = 0; i < direct.image.ranges.size(); ++i)
      ASSERT_NEAR(record.image.ranges[i], direct.image.ranges[i], 0.0006) << i;  // wire: mm
    ++seq;
  }
  EXPECT_FALSE(reader.next());
  // What comap-slave --replay reads.
  slave::ReplaySource replay(path("out.mcap"));
  EXPECT_EQ(replay.total(), 3u);
}

TEST_F(Import3dtkLog, ErrorsNameTheFileAndLeaveNoLog) {
  auto processor = make_processor();
  EXPECT_THROW(import_3dtk_log(path("scans"), path("empty.mcap"), processor),
               slave::Import3dtkError);
  EXPECT_THROW(import_3dtk_log(path("nowhere"), path("none.mcap"), processor),
               slave::Import3dtkError);
  write_scan(0, 20, 40, 1, {0, 0, 0}, {0, 0, 0});
  write_scan(1, 20, 40, 2, {10, 0, 0}, {0, 0, 0});
  fs::remove(dir_ / "scans" / "scan001.pose");
  try {
    import_3dtk_log(path("scans"), path("bad.mcap"), processor);
    FAIL() << "a scan without a .pose was imported";
  } catch (const slave::Import3dtkError& e) {
    EXPECT_NE(std::string(e.what()).find("scan001.3d"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("bad.mcap")));
  EXPECT_FALSE(fs::exists(path("bad.mcap.partial")));
}

// The 3DTK sample data (../shared/data/3dtk): two scans of the rotating SICK.
TEST_F(Import3dtkLog, TheSampleDataSet) {
  const std::string data = COMAP_SHARED_DATA "/3dtk";
  if (!fs::exists(data + "/scan000.3d"))
    GTEST_SKIP() << "no 3DTK sample data at " << data << " (scan000.3d): skipped";
  auto processor = make_processor();
  const auto imported = import_3dtk_log(data, path("3dtk.mcap"), processor);
  ASSERT_EQ(imported.size(), list_3dtk_scans(data).size());
  ASSERT_GE(imported.size(), 2u);
  EXPECT_EQ(imported[0].rows, 226);
  EXPECT_EQ(imported[0].cols, 360);
  EXPECT_LT(imported[0].fit_rms_m, 1e-4);
  EXPECT_EQ(dds::count_scans(path("3dtk.mcap")), imported.size());
}

}  // namespace import_3dtk_log_test
}  // namespace comap::sim
