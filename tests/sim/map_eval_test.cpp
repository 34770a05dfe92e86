#include "map_eval.h"

#include <gtest/gtest.h>

#include "geometry/pose.h"
#include "rosi_simulator.h"
#include "test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace map_eval_test {

class MapEval : public ::testing::Test {
 protected:
  void SetUp() override {
    stations = {geometry::planar_pose(1.0, 1.0, 0.6, 0.4),
                geometry::planar_pose(8.5, 4.5, 0.6, 3.5)};
    for (const SurfacePoint& s : world.sample_surfaces(0.02)) {
      bool seen = false;
      for (const auto& T : stations)
        seen = seen ||
               station_sees(world, T, model, s.position.cast<double>(), s.normal.cast<double>());
      if (seen) visible.push_back(s);
    }
  }

  World world = parse_world(testing::kRoomYaml, "room.yaml");
  range::RosiModel model;
  std::vector<Eigen::Isometry3d> stations;
  std::vector<SurfacePoint> visible;
};

TEST_F(MapEval, ExactSurfacePointsAreAccurateAndComplete) {
  std::vector<Eigen::Vector3f> points;
  for (const SurfacePoint& s : visible) points.push_back(s.position);
  const MapQuality q = evaluate_map(points, world, stations, model);
  EXPECT_EQ(q.num_map_points, points.size());
  EXPECT_LT(q.rms, 1e-5);
  EXPECT_LT(q.p95, 1e-5);
  EXPECT_EQ(q.num_visible, visible.size());
  EXPECT_DOUBLE_EQ(q.completeness_visible, 1.0);
  EXPECT_EQ(q.num_covered_visible, q.num_visible);
  // Two cones do not see the whole room; what they see is a sizeable part.
  EXPECT_GT(q.num_samples, q.num_visible);
  EXPECT_GT(q.completeness_world, 0.2);
  EXPECT_LT(q.completeness_world, 0.95);
  EXPECT_GE(q.num_covered, q.num_covered_visible);
}

TEST_F(MapEval, PointsOneCentimetreOffTheSurface) {
  std::vector<Eigen::Vector3f> points;
  for (const SurfacePoint& s : visible) points.push_back(s.position + 0.01f * s.normal);
  const MapQuality q = evaluate_map(points, world, stations, model);
  // Points near concave edges are a little closer to the neighbouring surface.
  EXPECT_NEAR(q.rms, 0.01, 0.0005);
  EXPECT_NEAR(q.p95, 0.01, 1e-5);
  EXPECT_NEAR(q.max, 0.01, 1e-5);
  EXPECT_DOUBLE_EQ(q.completeness_visible, 1.0);
}

TEST_F(MapEval, EmptyAndSparseMaps) {
  const MapQuality empty = evaluate_map({}, world, stations, model);
  EXPECT_EQ(empty.num_map_points, 0u);
  EXPECT_EQ(empty.num_covered, 0u);
  EXPECT_DOUBLE_EQ(empty.completeness_visible, 0.0);
  EXPECT_GT(empty.num_visible, 0u);
  // Every 10th visible sample still covers everything within 5 cm... at 2 cm spacing a
  // point covers a disc of about 5 cm radius, so a 20 cm stride leaves gaps.
  std::vector<Eigen::Vector3f> sparse;
  for (std::size_t i = 0; i < visible.size(); i += 50) sparse.push_back(visible[i].position);
  const MapQuality q = evaluate_map(sparse, world, stations, model);
  EXPECT_GT(q.completeness_visible, 0.05);
  EXPECT_LT(q.completeness_visible, 0.9);
}

TEST_F(MapEval, SimulatedScansGiveAMapOfSensorAccuracy) {
  std::vector<Eigen::Vector3f> exact, noisy;
  for (std::size_t k = 0; k < stations.size(); ++k) {
    range::RosiModel exact_model = model;
    exact_model.range_noise = 0.0;
    const auto a = simulate_scan(world, exact_model, stations[k], ScanNoise::none(), k);
    const auto b = simulate_scan(world, model, stations[k], ScanNoise{}, k);
    for (const auto& p : range::to_points(a)) exact.push_back((stations[k].cast<float>() * p));
    for (const auto& p : range::to_points(b)) noisy.push_back((stations[k].cast<float>() * p));
  }
  const MapQuality qe = evaluate_map(exact, world, stations, model);
  EXPECT_LT(qe.rms, 1e-4);
  // 1.5 deg between rows: far surfaces are sampled sparser than 5 cm.
  EXPECT_GT(qe.completeness_visible, 0.5);
  const MapQuality qn = evaluate_map(noisy, world, stations, model);
  EXPECT_GT(qn.rms, 0.002);
  EXPECT_LT(qn.rms, 0.0055);
  EXPECT_NEAR(qn.completeness_visible, qe.completeness_visible, 0.02);
}

// The offset finds a shift of the whole map that the RMS hardly shows: only the surfaces
// facing the shift move away from the truth.
TEST_F(MapEval, OffsetRecoversAShiftOfTheMap) {
  std::vector<Eigen::Vector3f> exact;
  for (const SurfacePoint& s : visible) exact.push_back(s.position);
  const MapQuality q0 = evaluate_map(exact, world, stations, model);
  ASSERT_TRUE(q0.offset_valid);
  EXPECT_LT(q0.offset.norm(), 1e-5);
  EXPECT_GT(q0.num_offset_points, 1000u);
  EXPECT_LT(q0.wall_thickness_p95, 2e-5);
  for (const Eigen::Vector3f& shift :
       {Eigen::Vector3f(0.01f, 0, 0), Eigen::Vector3f(0, 0.01f, 0), Eigen::Vector3f(0, 0, 0.01f),
        Eigen::Vector3f(0.006f, -0.006f, 0.0045f)}) {
    SCOPED_TRACE(shift.transpose());
    std::vector<Eigen::Vector3f> shifted = exact;
    for (auto& p : shifted) p += shift;
    const MapQuality q = evaluate_map(shifted, world, stations, model);
    ASSERT_TRUE(q.offset_valid);
    // Within 2 mm: the two stations see few surfaces facing x (0.3 % of the points), so
    // edges that a shift moves onto other surfaces weigh on that component.
    EXPECT_LT((q.offset - shift.cast<double>()).norm(), 0.002) << q.offset.transpose();
    EXPECT_NEAR(q.wall_thickness_p95, 2.0 * q.p95, 1e-12);
  }
}

TEST_F(MapEval, OffsetNeedsSurfacesOfEveryDirection) {
  std::vector<Eigen::Vector3f> floor_only;
  for (const SurfacePoint& s : visible)
    if (s.kind == SurfaceKind::floor) floor_only.push_back(s.position);
  ASSERT_FALSE(floor_only.empty());
  EXPECT_FALSE(evaluate_map(floor_only, world, stations, model).offset_valid);
}

}  // namespace map_eval_test
}  // namespace comap::sim
