#include "range/row_triangulation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "support/ray_box.h"

namespace comap::range {
namespace row_triangulation_test {

using Eigen::Vector3f;
using range::RangeImage;
using range::RosiModel;

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

// Range along the unit ray `d` to the nearest surface, 0 for none.
using Scene = std::function<float(const Vector3f& d)>;

RangeImage cast(const RosiModel& model, const Scene& scene) {
  RangeImage image = model.empty_image();
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      image.ranges[static_cast<std::size_t>(r) * image.cols + c] =
          scene(range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]));
  return image;
}

// The plane n.p = distance (n unit, pointing away from the sensor).
float hit_plane(const Vector3f& d, const Vector3f& n, float distance) {
  const float cos_incidence = n.dot(d);
  return cos_incidence > 1e-6f ? distance / cos_incidence : 0.0f;
}

// An axis-aligned box [lo, hi] (ray from the origin, which is outside).
float hit_box(const Vector3f& d, const Vector3f& lo, const Vector3f& hi) {
  return testing_support::ray_box(d, lo, hi, false);
}

Scene box_before_wall(float scale) {
  return [scale](const Vector3f& d) {
    const float wall = hit_plane(d, Vector3f::UnitX(), 4.0f * scale);
    const float box =
        hit_box(d, Vector3f(2.0f, -0.4f, -0.3f) * scale, Vector3f(2.5f, 0.4f, 0.5f) * scale);
    return box > 0.0f ? box : wall;
  };
}

Vector3f face_normal(const mesh::Mesh& mesh, const std::array<std::uint32_t, 3>& t) {
  const Vector3f& a = mesh.vertices[t[0]];
  return (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
}

Vector3f centroid(const mesh::Mesh& mesh, const std::array<std::uint32_t, 3>& t) {
  return (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0f;
}

// 120 row pairs (119 + the half-turn seam) x (2 per quad, one less beside the axis).
constexpr std::size_t kFullPlaneTriangles = 120 * (2 * 400 - 2);

TEST(RowTriangulation, PlaneFacingTheSensorGivesEveryTriangle) {
  const RangeImage image =
      cast(RosiModel{}, [](const Vector3f& d) { return hit_plane(d, Vector3f::UnitX(), 3.0f); });
  const mesh::Mesh mesh = triangulate_rows(image);
  ASSERT_TRUE(mesh.is_consistent());
  // Every pixel is a vertex, plus one apex per row on the rotation axis (welded along runs).
  EXPECT_GE(mesh.vertices.size(), 48000u + 1);
  EXPECT_EQ(mesh.triangles.size(), kFullPlaneTriangles);

  TriangulationOptions open;
  open.close_half_turn = false;
  EXPECT_EQ(triangulate_rows(image, open).triangles.size(), 119u * (2 * 400 - 2));
}

TEST(RowTriangulation, TiltedPlaneNormalsFaceTheSensorOnBothSidesOfTheMiddleBeam) {
  for (int beams : {400, 401}) {
    RosiModel model;
    model.beams = beams;
    model.fan_degrees = 0.25 * beams;  // 401 beams put the middle one on the axis
    const Vector3f n = Vector3f(1.0f, 0.15f, -0.1f).normalized();  // <= 60 deg incidence
    const RangeImage image = cast(model, [&](const Vector3f& d) { return hit_plane(d, n, 3.0f); });
    RowTriangulator triangulator;
    mesh::Mesh mesh;
    triangulator.triangulate(image, mesh);
    const std::vector<std::int32_t>& vertex_of_pixel = triangulator.vertex_of_pixel();
    EXPECT_EQ(mesh.triangles.size(), kFullPlaneTriangles) << beams << " beams";
    ASSERT_EQ(vertex_of_pixel.size(), image.size());

    // Side of the middle beam of each triangle, from the column of a corner off the axis.
    const int middle = beams / 2;
    std::vector<int> column_of_vertex(mesh.vertices.size(), -1);
    for (int r = 0; r < image.rows; ++r)
      for (int c = 0; c < image.cols; ++c)
        column_of_vertex[vertex_of_pixel[static_cast<std::size_t>(r) * image.cols + c]] = c;
    int left = 0, right = 0;
    for (const auto& t : mesh.triangles) {
      const Vector3f f = face_normal(mesh, t).normalized();
      ASSERT_LT(f.dot(centroid(mesh, t)), 0.0f) << "triangle faces away from the sensor";
      ASSERT_GT(f.dot(-n), 0.999f);
      int column = -1;
      for (auto v : t)
        if (column_of_vertex[v] >= 0 && column_of_vertex[v] != middle - (beams % 2 ? 0 : 1) &&
            column_of_vertex[v] != middle)
          column = column_of_vertex[v];
      if (column >= 0) (column < middle ? left : right) += 1;
    }
    EXPECT_GT(left, 10000);
    EXPECT_GT(right, 10000);
    // Per side of the middle beam, by pixel: every vertex normal faces the sensor.
    int checked_left = 0, checked_right = 0;
    for (int r = 0; r < image.rows; ++r)
      for (int c = 0; c < image.cols; ++c) {
        const std::int32_t v = vertex_of_pixel[static_cast<std::size_t>(r) * image.cols + c];
        ASSERT_GE(v, 0);
        const Vector3f& normal = mesh.normals[v];
        EXPECT_NEAR(normal.norm(), 1.0f, 1e-4f);
        ASSERT_LT(normal.dot(mesh.vertices[v]), 0.0f);
        ASSERT_GT(normal.dot(-n), 0.999f) << "row " << r << " col " << c;
        (c < middle ? checked_left : checked_right) += 1;
      }
    EXPECT_GT(checked_left, 20000);
    EXPECT_GT(checked_right, 20000);
  }
}

TEST(RowTriangulation, BoxBeforeWallIsNotBridgedToTheWall) {
  const RangeImage image = cast(RosiModel{}, box_before_wall(1.0f));
  auto on_box = [](const Vector3f& v) { return v.x() < 3.0f; };
  auto count = [&](const mesh::Mesh& mesh, int* box, int* wall, int* bridging) {
    *box = *wall = *bridging = 0;
    for (const auto& t : mesh.triangles) {
      const int n =
          on_box(mesh.vertices[t[0]]) + on_box(mesh.vertices[t[1]]) + on_box(mesh.vertices[t[2]]);
      (n == 3 ? *box : n == 0 ? *wall : *bridging) += 1;
    }
  };
  int box, wall, bridging;
  count(triangulate_rows(image), &box, &wall, &bridging);
  EXPECT_EQ(bridging, 0);
  EXPECT_GT(box, 5000);
  EXPECT_GT(wall, 50000);

  // Without the threshold the row order alone would bridge the silhouette.
  TriangulationOptions everything;
  everything.edge_factor = 1e6f;
  count(triangulate_rows(image, everything), &box, &wall, &bridging);
  EXPECT_GT(bridging, 500);
}

TEST(RowTriangulation, EdgeThresholdScalesWithRange) {
  TriangulationOptions options;
  const float noise = options.noise_factor * options.range_noise;
  const float step = 0.25f * kDeg;
  EXPECT_NEAR(max_edge_length(options, 4.0f, step) - noise,
              2.0f * (max_edge_length(options, 2.0f, step) - noise), 1e-6f);
  EXPECT_NEAR(max_edge_length(options, 0.0f, step), noise, 1e-7f);

  // Without the noise term the threshold is scale free: the same scene at half, single and
  // double size keeps the same triangles.
  TriangulationOptions exact;
  exact.range_noise = 0.0f;
  const std::size_t reference =
      triangulate_rows(cast(RosiModel{}, box_before_wall(1.0f)), exact).triangles.size();
  for (float scale : {0.5f, 2.0f}) {
    const std::size_t n =
        triangulate_rows(cast(RosiModel{}, box_before_wall(scale)), exact).triangles.size();
    EXPECT_NEAR(static_cast<double>(n), static_cast<double>(reference), 10.0) << scale;
  }

  // A fixed 10 cm step in a wall is a depth jump at 1 m but within the point spacing at 8 m.
  auto step_wall = [](float distance) {
    return [distance](const Vector3f& d) {
      const float near = hit_plane(d, Vector3f::UnitX(), distance);
      return near * d.y() > 0.3f * distance ? hit_plane(d, Vector3f::UnitX(), distance + 0.1f)
                                            : near;
    };
  };
  auto bridging = [](const mesh::Mesh& mesh, float distance) {
    int n = 0;
    for (const auto& t : mesh.triangles) {
      int far = 0;
      for (auto i : t) far += mesh.vertices[i].x() > distance + 0.05f;
      n += far == 1 || far == 2;
    }
    return n;
  };
  EXPECT_EQ(bridging(triangulate_rows(cast(RosiModel{}, step_wall(1.0f))), 1.0f), 0);
  EXPECT_GT(bridging(triangulate_rows(cast(RosiModel{}, step_wall(8.0f))), 8.0f), 100);

  // Grazing surfaces go: a floor 0.3 m below the sensor, seen along the fan out to 8 m. An
  // edge stretched 3 times is about 70 deg incidence (a little more where the slope runs
  // oblique to the grid); the noise term lets close, finely sampled surfaces tilt further.
  const Vector3f down = Vector3f(0.0f, 0.0f, -1.0f);
  const RangeImage floor = cast(RosiModel{}, [&](const Vector3f& d) {
    const float r = hit_plane(d, down, 0.3f);
    return r < 8.0f ? r : 0.0f;
  });
  auto seen_beyond = [](const mesh::Mesh& mesh, float degrees) {
    int n = 0;
    for (const auto& t : mesh.triangles) {
      const Vector3f f = face_normal(mesh, t).normalized();
      const Vector3f c = centroid(mesh, t).normalized();
      n += -f.dot(c) < std::cos(degrees * kDeg);
    }
    return n;
  };
  const mesh::Mesh kept = triangulate_rows(floor);
  const mesh::Mesh strict = triangulate_rows(floor, exact);
  TriangulationOptions everything;
  everything.edge_factor = 1e6f;
  const mesh::Mesh all = triangulate_rows(floor, everything);
  EXPECT_GT(seen_beyond(all, 82.0f), 5000);
  EXPECT_EQ(seen_beyond(kept, 82.0f), 0);
  EXPECT_EQ(seen_beyond(strict, 78.0f), 0);
  EXPECT_GT(strict.triangles.size(), 10000u);
}

TEST(RowTriangulation, MissingReturnsDropTheirTriangles) {
  RangeImage image =
      cast(RosiModel{}, [](const Vector3f& d) { return hit_plane(d, Vector3f::UnitX(), 3.0f); });
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> row(1, image.rows - 2), col(0, image.cols - 1);
  const float bad[] = {0.0f, std::nanf(""), -1.0f, std::numeric_limits<float>::infinity()};
  std::vector<char> missing(image.size(), 0);
  for (int i = 0; i < 1500; ++i) {
    const int r = row(rng), c = col(rng);
    if (std::abs(2 * c - (image.cols - 1)) < 8) continue;  // keep clear of the axis fan
    const std::size_t p = static_cast<std::size_t>(r) * image.cols + c;
    missing[p] = 1;
    image.ranges[p] = bad[i % 4];
  }
  auto gone = [&](int r, int c) { return missing[static_cast<std::size_t>(r) * image.cols + c]; };
  std::size_t removed = 0;
  for (int r = 0; r + 1 < image.rows; ++r)
    for (int c = 0; c + 1 < image.cols; ++c) {
      removed += gone(r, c) || gone(r, c + 1) || gone(r + 1, c);
      removed += gone(r, c + 1) || gone(r + 1, c + 1) || gone(r + 1, c);
    }
  RowTriangulator triangulator;
  mesh::Mesh mesh;
  triangulator.triangulate(image, mesh);
  const std::vector<std::int32_t>& vertex_of_pixel = triangulator.vertex_of_pixel();
  EXPECT_EQ(mesh.triangles.size(), kFullPlaneTriangles - removed);
  for (std::size_t p = 0; p < image.size(); ++p)
    if (missing[p]) {
      EXPECT_EQ(vertex_of_pixel[p], -1);
    }
  for (const auto& v : mesh.vertices) ASSERT_TRUE(v.allFinite());
}

// Around the rotation axis the triangles form one fan: each has one corner on the axis, an
// apex angle of one rotation step, none crosses the axis, and together they turn once.
TEST(RowTriangulation, NoSliverAtTheCentre) {
  for (int beams : {400, 401}) {
    RosiModel model;
    model.beams = beams;
    model.fan_degrees = 0.25 * beams;
    const Vector3f n = Vector3f(1.0f, -0.1f, 0.2f).normalized();
    const mesh::Mesh mesh =
        triangulate_rows(cast(model, [&](const Vector3f& d) { return hit_plane(d, n, 2.5f); }));
    const float dphi = 1.5f * kDeg;
    // Radius of the innermost ring of beams around the axis, at about this range.
    const float ring = 2.5f * (beams % 2 ? 0.25f : 0.125f) * kDeg;
    auto on_axis = [](const Vector3f& v) { return std::hypot(v.y(), v.z()) < 1e-6f; };
    double fan_angle = 0.0;
    int fan = 0;
    for (const auto& t : mesh.triangles) {
      const Vector3f p[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
      const Vector3f f = (p[1] - p[0]).cross(p[2] - p[0]);
      float longest = 0.0f;
      for (int i = 0; i < 3; ++i) longest = std::max(longest, (p[(i + 1) % 3] - p[i]).norm());
      ASSERT_GT(0.5f * f.norm(), 1e-3f * longest * longest) << "degenerate triangle";
      const int axis = on_axis(p[0]) + on_axis(p[1]) + on_axis(p[2]);
      ASSERT_LE(axis, 1) << "two corners on the rotation axis";
      if (axis == 1) {
        const int a = on_axis(p[0]) ? 0 : on_axis(p[1]) ? 1 : 2;
        const Vector3f u = p[(a + 1) % 3] - p[a], v = p[(a + 2) % 3] - p[a];
        const float apex = std::acos(u.dot(v) / (u.norm() * v.norm()));
        EXPECT_NEAR(apex, dphi, 0.2f * dphi);
        EXPECT_LT(f.dot(p[a] + u + v), 0.0f) << "fan triangle faces away";
        fan_angle += apex;
        ++fan;
        continue;
      }
      // No other edge passes near the axis: it would span the fan.
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2f a(p[i].y(), p[i].z()), b(p[(i + 1) % 3].y(), p[(i + 1) % 3].z());
        const Eigen::Vector2f ab = b - a;
        const float s = std::clamp(-a.dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
        ASSERT_GT((a + s * ab).norm(), 0.5f * ring) << "edge crosses the rotation axis";
      }
    }
    EXPECT_EQ(fan, 2 * 120) << beams << " beams";
    EXPECT_NEAR(fan_angle, 2.0 * M_PI, 0.01) << beams << " beams";
  }
}

TEST(RowTriangulation, IntensitiesBecomeGreyColours) {
  RosiModel model;
  model.rows = 10;
  model.beams = 20;
  RangeImage image =
      cast(model, [](const Vector3f& d) { return hit_plane(d, Vector3f::UnitX(), 2.0f); });
  const mesh::Mesh plain = triangulate_rows(image);
  EXPECT_TRUE(plain.colours.empty());
  image.intensities.assign(image.size(), 77);
  const mesh::Mesh grey = triangulate_rows(image);
  ASSERT_EQ(grey.colours.size(), grey.vertices.size());
  EXPECT_EQ(grey.colours.front()[0], 77);
  EXPECT_EQ(grey.triangles.size(), plain.triangles.size());

  image.ranges.pop_back();
  EXPECT_THROW(triangulate_rows(image), std::invalid_argument);
}

// The virtual axis column's apex takes the grey of the straddling beams that returned: a
// missing beam (no range; its intensity 0 as the scanner reports it, or left over) is not
// averaged in.
TEST(RowTriangulation, ApexGreyAveragesOnlyTheReturnsThatExist) {
  const RangeImage plane =
      cast(RosiModel{}, [](const Vector3f& d) { return hit_plane(d, Vector3f::UnitX(), 3.0f); });
  auto apex_greys = [](const mesh::Mesh& mesh) {
    std::vector<int> greys;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
      if (std::hypot(mesh.vertices[v].y(), mesh.vertices[v].z()) < 1e-6f)
        greys.push_back(mesh.colours[v][0]);
    return greys;
  };
  for (const std::uint8_t left_over : {0, 50}) {
    RangeImage image = plane;
    image.intensities.assign(image.size(), 200);
    for (int r = 0; r < image.rows; ++r) {
      const std::size_t p = static_cast<std::size_t>(r) * image.cols + 199;  // beam 199 of 400
      image.ranges[p] = 0.0f;
      image.intensities[p] = left_over;
    }
    const std::vector<int> greys = apex_greys(triangulate_rows(image));
    ASSERT_FALSE(greys.empty());
    for (const int grey : greys)
      EXPECT_EQ(grey, 200) << "intensity of the missing beam " << int(left_over);
  }
  // Both beams returned: their mean.
  RangeImage both = plane;
  both.intensities.assign(both.size(), 200);
  for (int r = 0; r < both.rows; ++r)
    both.intensities[static_cast<std::size_t>(r) * both.cols + 199] = 101;
  for (const int grey : apex_greys(triangulate_rows(both))) EXPECT_EQ(grey, 151);
}

}  // namespace row_triangulation_test
}  // namespace comap::range
