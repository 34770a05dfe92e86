#include "import_3dtk.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "mesh/mesh_io.h"
#include "range/beam_grid.h"
#include "range/row_triangulation.h"

namespace comap::slave {
namespace import_3dtk_test {

constexpr double kDeg = M_PI / 180.0;
const std::string kData = COMAP_SHARED_DATA "/3dtk";

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// A small scanner in 3DTK's format: lines of `beams` points from theta = 0 to 180 deg about
// 3DTK's x axis, the plane turning by `dphi` per line, all on a sphere of radius 200 cm except
// every 7th point, which is missing.
std::string synthetic_3d(int lines, int beams, double dphi_deg) {
  std::ostringstream out;
  for (int l = 0; l < lines; ++l)
    for (int b = 0; b < beams; ++b) {
      const double theta = b * 180.0 / beams * kDeg, phi = (30.0 + l * dphi_deg) * kDeg;
      const double r = (l * beams + b) % 7 == 3 ? 0.0 : 200.0 + b;
      // 3DTK: x right, y up, z forward; the plane direction (cos phi, sin phi) in (-y, z).
      out << r * std::cos(theta) << ' ' << -r * std::sin(theta) * std::cos(phi) << ' '
          << r * std::sin(theta) * std::sin(phi) << '\n';
    }
  return out.str();
}

TEST(Import3dtk, SyntheticScanFitsTheBeamModel) {
  std::istringstream in(synthetic_3d(40, 90, 1.0));
  const Scan3dtk scan = parse_3dtk_points(in, "synthetic.3d");
  ASSERT_EQ(scan.image.rows, 40);
  ASSERT_EQ(scan.image.cols, 90);
  ASSERT_TRUE(scan.image.is_consistent());
  EXPECT_EQ(scan.fit.rotation_axis, 0);
  EXPECT_NEAR(scan.fit.theta_first_deg, 0.0, 1e-3);
  EXPECT_NEAR(scan.fit.theta_step_deg, 2.0, 1e-4);
  EXPECT_NEAR(scan.fit.phi_first_deg, 30.0, 1e-3);
  EXPECT_NEAR(scan.fit.phi_step_min_deg, 1.0, 1e-4);
  EXPECT_NEAR(scan.fit.phi_step_max_deg, 1.0, 1e-4);
  EXPECT_LT(scan.fit.max_residual_m, 1e-5);
  EXPECT_EQ(scan.fit.missing_points, 40u * 90 / 7 + (40 * 90 % 7 > 3));
  EXPECT_EQ(scan.image.range(0, 3), 0.0f);
  EXPECT_NEAR(scan.image.range(1, 5), 2.05f, 1e-5);

  // The sensor frame maps into the robot frame like the 3DTK axes do.
  const Eigen::Vector3d p3(std::cos(10 * 2 * kDeg) * 210,
                           -std::sin(20 * kDeg) * 210 * std::cos(31 * kDeg),
                           std::sin(20 * kDeg) * 210 * std::sin(31 * kDeg));
  const Eigen::Vector3d ps =
      range::beam_point(2.10f, scan.image.beam_angles[10], scan.image.row_angles[1]).cast<double>();
  EXPECT_TRUE((scan.T_robot_sensor * ps).isApprox(point_from_3dtk(p3), 1e-5));
  EXPECT_TRUE(point_from_3dtk({100, 200, 300}).isApprox(Eigen::Vector3d(3, -1, 2)));
}

TEST(Import3dtk, ErrorsNameTheFileAndLine) {
  auto message = [](const std::string& text, const Import3dtkOptions& options = {}) {
    std::istringstream in(text);
    try {
      parse_3dtk_points(in, "bad.3d", options);
    } catch (const Import3dtkError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("1 2 3\n4 five 6\n"), "bad.3d:2: 'five' is not a number");
  EXPECT_EQ(message("1 2 3\n4 5\n"), "bad.3d:2: expected 'x y z', got '4 5'");
  EXPECT_EQ(message(""), "bad.3d: no points");
  Import3dtkOptions seven;
  seven.points_per_line = 7;
  EXPECT_EQ(message(synthetic_3d(2, 10, 1.0), seven),
            "bad.3d: 20 points are not a whole number of lines of 7");

  std::istringstream pose("1 2 3\n");
  EXPECT_THROW(parse_3dtk_pose(pose, "p.pose"), Import3dtkError);
  std::istringstream frames(
      "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n1 0 0 0 0 1 0 0 0 0 1 0 5 5 5 2 2\n");
  try {
    parse_3dtk_frames(frames, "f.frames");
    FAIL();
  } catch (const Import3dtkError& e) {
    EXPECT_EQ(std::string(e.what()),
              "f.frames:2: last matrix row is not 0 0 0 1 (not a rigid transform)");
  }
  EXPECT_THROW(load_3dtk_scan("/nonexistent/scan.3d"), Import3dtkError);
}

TEST(Import3dtk, PosesBecomeRightHandedMetres) {
  // 90 deg about 3DTK's up axis (y3): the robot's forward axis must land where the 3DTK
  // rotation puts 3DTK's forward axis (z3), read in comap's axes.
  std::istringstream pose("100 0 300\n0 90 0\n");
  const Eigen::Isometry3d T = parse_3dtk_pose(pose, "p.pose");
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(3, -1, 0)));
  const Eigen::Vector3d forward = T.linear() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d forward3 =
      Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(forward.isApprox(point_from_3dtk(forward3) * 100, 1e-9));
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);

  std::istringstream frames("0 0 -1 0 0 1 0 0 1 0 0 0 100 0 300 1 1\n");
  const auto list = parse_3dtk_frames(frames, "f.frames");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].colour, 1);
  EXPECT_TRUE(list[0].T_world_robot.isApprox(T, 1e-9));
}

struct MeshStats {
  std::size_t triangles = 0;
  double long_share = 0.0;           // longest edge > 3 x the local point spacing
  std::size_t beyond_allowance = 0;  // longest edge > 3 x spacing + the noise term
  std::size_t jumps = 0;             // ranges of the corners differ by > 10 % + 2 cm: a depth jump
};

// The local point spacing of a triangle: the larger grid step r * max(dtheta, |sin theta|
// dphi) over its corners.
MeshStats measure(const mesh::Mesh& mesh, double dtheta, double dphi, double noise_term) {
  MeshStats stats;
  stats.triangles = mesh.triangles.size();
  std::size_t longer = 0;
  for (const auto& t : mesh.triangles) {
    double spacing = 0.0, longest = 0.0, r_min = INFINITY, r_max = 0.0;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d p = mesh.vertices[t[i]].cast<double>();
      const double r = p.norm();
      r_min = std::min(r_min, r);
      r_max = std::max(r_max, r);
      const double sin_theta = std::hypot(p.y(), p.z()) / r;
      spacing = std::max(spacing, r * std::max(dtheta, sin_theta * dphi));
      longest = std::max(
          longest,
          static_cast<double>((mesh.vertices[t[(i + 1) % 3]] - mesh.vertices[t[i]]).norm()));
    }
    longer += longest > 3.0 * spacing;
    stats.beyond_allowance += longest > 3.0 * spacing + noise_term + 1e-4;
    stats.jumps += r_max - r_min > 0.1 * r_min + 0.02;
  }
  stats.long_share = stats.triangles ? double(longer) / stats.triangles : 0.0;
  return stats;
}

void expect_same(const mesh::Mesh& a, const mesh::Mesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.colours.size(), b.colours.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    ASSERT_EQ(a.vertices[i], b.vertices[i]) << "vertex " << i;
    ASSERT_EQ(a.normals[i], b.normals[i]) << "normal " << i;
  }
  EXPECT_EQ(a.colours, b.colours);
  EXPECT_EQ(a.triangles, b.triangles);
}

class Real3dtk : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    path_ = kData + "/" + GetParam() + ".3d";
    if (!exists(path_)) GTEST_SKIP() << "3DTK sample scan not found at " << path_;
  }
  std::string path_;
};

TEST_P(Real3dtk, LoadsAsAnOrganizedImageThatTheBeamModelReproduces) {
  const Scan3dtk scan = load_3dtk_scan(path_);
  // 81,360 points: 226 scan lines of 360 points (0.5 deg over 180 deg), not 360 x 226.
  EXPECT_EQ(scan.image.rows, 226);
  EXPECT_EQ(scan.image.cols, 360);
  EXPECT_EQ(scan.image.size(), 81360u);
  ASSERT_TRUE(scan.image.is_consistent());
  const FanFit& fit = scan.fit;
  std::printf(
      "[3dtk] %s: axis %c (%.4f deg off), theta %.4f + %.5f deg * col, phi %.3f .. %.3f deg, "
      "step %.5f .. %.5f deg; residual rms %.3g m, max %.3g m; %zu valid, %zu missing\n",
      GetParam(), "xyz"[fit.rotation_axis], fit.axis_deviation_deg, fit.theta_first_deg,
      fit.theta_step_deg, fit.phi_first_deg, fit.phi_last_deg, fit.phi_step_min_deg,
      fit.phi_step_max_deg, fit.rms_residual_m, fit.max_residual_m, fit.valid_points,
      fit.missing_points);
  EXPECT_EQ(fit.rotation_axis, 0);
  EXPECT_LT(fit.axis_deviation_deg, 0.01);
  EXPECT_NEAR(fit.theta_first_deg, 0.0, 0.01);
  EXPECT_NEAR(fit.theta_step_deg, 0.5, 1e-4);
  EXPECT_NEAR(fit.phi_step_min_deg, 0.5169, 0.002);
  EXPECT_NEAR(fit.phi_step_max_deg, 0.5169, 0.002);
  EXPECT_LT(fit.rms_residual_m, 1e-3);
  EXPECT_LT(fit.max_residual_m, 5e-3);
  EXPECT_GT(fit.missing_points, 1000u);  // SICK overflow at 32.77 m
  EXPECT_LT(fit.missing_points, 3000u);

  ASSERT_TRUE(scan.T_world_robot_odometry.has_value());
  ASSERT_TRUE(scan.T_world_robot_registered().has_value());
  ASSERT_EQ(scan.frames.size(), 3u);
  // The registration corrects the odometry by centimetres, not metres.
  const Eigen::Isometry3d delta =
      scan.T_world_robot_odometry->inverse() * *scan.T_world_robot_registered();
  EXPECT_LT(delta.translation().norm(), 0.1);
  EXPECT_LT(Eigen::AngleAxisd(delta.linear()).angle(), 2.0 * kDeg);
  std::printf("[3dtk] %s: odometry t = (%.3f %.3f %.3f) m, registered t = (%.3f %.3f %.3f) m\n",
              GetParam(), scan.T_world_robot_odometry->translation().x(),
              scan.T_world_robot_odometry->translation().y(),
              scan.T_world_robot_odometry->translation().z(),
              scan.T_world_robot_registered()->translation().x(),
              scan.T_world_robot_registered()->translation().y(),
              scan.T_world_robot_registered()->translation().z());
}

// The scans cover 116 deg of rotation with an unsymmetric fan (0 .. 179.5 deg): no half-turn
// seam joins their last row to the first (range/beam_grid.h).
TEST_P(Real3dtk, HasNoHalfTurnSeam) {
  const range::BeamGrid grid(load_3dtk_scan(path_).image);
  EXPECT_FALSE(grid.seam);
  EXPECT_NEAR(grid.sin_theta[0], 0.0f, 1e-3f);  // beam 0 lies on the rotation axis
  range::BeamGrid::Neighbour nb[range::BeamGrid::kMaxNeighbours];
  EXPECT_EQ(grid.neighbours(0, 100, nb), 3);
}

TEST_P(Real3dtk, TriangulatesWithoutBridgingAndExportsAMeshThatReadsBack) {
  const Scan3dtk scan = load_3dtk_scan(path_);
  const double dtheta = scan.fit.theta_step_deg * kDeg;
  const double dphi = scan.fit.phi_step_max_deg * kDeg;
  range::RowTriangulator triangulator;
  mesh::Mesh mesh;
  triangulator.triangulate(scan.image, mesh);
  const auto start = std::chrono::steady_clock::now();
  constexpr int kRuns = 20;
  for (int i = 0; i < kRuns; ++i) triangulator.triangulate(scan.image, mesh);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      kRuns;
  const range::TriangulationOptions& options = triangulator.options();
  const double noise_term = options.noise_factor * options.range_noise;
  const MeshStats stats = measure(mesh, dtheta, dphi, noise_term);
  range::TriangulationOptions geometric = options;
  geometric.noise_factor = 0.0f;
  const MeshStats strict = measure(triangulate_rows(scan.image, geometric), dtheta, dphi, 0.0);
  std::printf(
      "[3dtk] %s: %zu vertices, %zu triangles (%.1f%% of the %d x 2 candidates) in %.3f ms; "
      "%.2f%% longer than 3x the local point spacing, %zu beyond 3x spacing + %.0f mm noise "
      "term, %zu across depth jumps; without the noise term %zu triangles, %.3f%% longer\n",
      GetParam(), mesh.vertices.size(), stats.triangles,
      100.0 * stats.triangles / (2.0 * 225 * 359), 225 * 359, ms, 100.0 * stats.long_share,
      stats.beyond_allowance, 1000 * noise_term, stats.jumps, strict.triangles,
      100.0 * strict.long_share);
  EXPECT_GT(stats.triangles, 100000u);
  EXPECT_EQ(stats.jumps, 0u);
  EXPECT_LT(stats.beyond_allowance, 10u);  // welded axis vertices move to their mean
  EXPECT_EQ(strict.jumps, 0u);
  EXPECT_LT(strict.long_share, 0.001);
  // Triangles face the sensor.
  std::size_t away = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[t[0]];
    away += (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).dot(a) > 0.0f;
  }
  EXPECT_EQ(away, 0u);

  // Export: PLY binary and ASCII read back identically; OBJ is written whole.
  const std::string base = ::testing::TempDir() + "/comap_" + GetParam();
  mesh::write_ply_file(base + "_bin.ply", mesh, mesh::PlyFormat::kBinaryLittleEndian);
  mesh::write_ply_file(base + "_ascii.ply", mesh, mesh::PlyFormat::kAscii);
  mesh::write_obj_file(base + ".obj", mesh);
  expect_same(mesh, mesh::read_ply_file(base + "_bin.ply"));
  expect_same(mesh, mesh::read_ply_file(base + "_ascii.ply"));
  std::ifstream obj(base + ".obj");
  std::string line;
  std::size_t v = 0, vn = 0, f = 0;
  while (std::getline(obj, line)) {
    v += line.rfind("v ", 0) == 0;
    vn += line.rfind("vn ", 0) == 0;
    f += line.rfind("f ", 0) == 0;
  }
  EXPECT_EQ(v, mesh.vertices.size());
  EXPECT_EQ(vn, mesh.normals.size());
  EXPECT_EQ(f, mesh.triangles.size());
  std::remove((base + "_bin.ply").c_str());
  std::remove((base + "_ascii.ply").c_str());
  std::remove((base + ".obj").c_str());
}

INSTANTIATE_TEST_SUITE_P(SampleScans, Real3dtk, ::testing::Values("scan000", "scan001"));

}  // namespace import_3dtk_test
}  // namespace comap::slave
