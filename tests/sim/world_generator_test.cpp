// The generated world family: deterministic, within building norms, and every world written
// and read back through the strict world reader unchanged.
#include "world_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "stereo_renderer.h"
#include "world_reader.h"
#include "world_writer.h"

namespace comap::sim {
namespace world_generator_test {

void expect_material(const Material& a, const Material& b, const std::string& what) {
  EXPECT_EQ(a.name, b.name) << what;
  EXPECT_TRUE(a.colour == b.colour) << what;
  EXPECT_EQ(a.reflectivity, b.reflectivity) << what;
}

void expect_near(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12) << what;
}

void expect_equal(const WorldSpec& a, const WorldSpec& b) {
  EXPECT_EQ(a.name, b.name);
  expect_near(a.footprint_min, b.footprint_min, "footprint");
  expect_near(a.footprint_max, b.footprint_max, "footprint");
  EXPECT_EQ(a.floor.height, b.floor.height);
  EXPECT_EQ(a.ceiling.height, b.ceiling.height);
  expect_material(a.floor.material, b.floor.material, "floor");
  expect_material(a.ceiling.material, b.ceiling.material, "ceiling");
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) {
    const std::string w = "wall " + a.walls[i].name;
    EXPECT_EQ(a.walls[i].name, b.walls[i].name);
    expect_near(a.walls[i].from, b.walls[i].from, w);
    expect_near(a.walls[i].to, b.walls[i].to, w);
    EXPECT_EQ(a.walls[i].thickness, b.walls[i].thickness) << w;
    EXPECT_EQ(a.walls[i].height, b.walls[i].height) << w;
    expect_material(a.walls[i].material, b.walls[i].material, w);
  }
  ASSERT_EQ(a.furniture.size(), b.furniture.size());
  for (std::size_t i = 0; i < a.furniture.size(); ++i) {
    const Furniture &x = a.furniture[i], &y = b.furniture[i];
    EXPECT_EQ(x.name, y.name);
    expect_near(x.centre, y.centre, x.name);
    expect_near(x.size, y.size, x.name);
    EXPECT_NEAR(x.yaw, y.yaw, 1e-12) << x.name;
    EXPECT_EQ(x.base, y.base) << x.name;
    EXPECT_EQ(x.cylinder, y.cylinder) << x.name;
    expect_material(x.material, y.material, x.name);
  }
  ASSERT_EQ(a.doors.size(), b.doors.size());
  for (std::size_t i = 0; i < a.doors.size(); ++i) {
    const Door &x = a.doors[i], &y = b.doors[i];
    EXPECT_EQ(x.name, y.name);
    expect_near(x.centre, y.centre, x.name);
    expect_near(x.normal, y.normal, x.name);
    EXPECT_EQ(x.width, y.width) << x.name;
    EXPECT_EQ(x.height, y.height) << x.name;
    EXPECT_EQ(x.wall_thickness, y.wall_thickness) << x.name;
    EXPECT_EQ(x.handle_right, y.handle_right) << x.name;
    EXPECT_EQ(x.leaves, y.leaves) << x.name;
    EXPECT_EQ(x.has_frame, y.has_frame) << x.name;
    EXPECT_EQ(x.glazed, y.glazed) << x.name;
    EXPECT_EQ(x.handle_shape, y.handle_shape) << x.name;
    EXPECT_EQ(x.handle_height, y.handle_height) << x.name;
    expect_material(x.leaf, y.leaf, x.name);
    expect_material(x.handle, y.handle, x.name);
    if (x.has_frame) expect_material(x.frame, y.frame, x.name);
    if (x.glazed) expect_material(x.glass, y.glass, x.name);
  }
  ASSERT_EQ(a.extinguishers.size(), b.extinguishers.size());
  for (std::size_t i = 0; i < a.extinguishers.size(); ++i) {
    const Extinguisher &x = a.extinguishers[i], &y = b.extinguishers[i];
    EXPECT_EQ(x.name, y.name);
    expect_near(x.base, y.base, x.name);
    EXPECT_EQ(x.radius, y.radius) << x.name;
    EXPECT_EQ(x.height, y.height) << x.name;
    expect_material(x.material, y.material, x.name);
  }
  ASSERT_EQ(a.decals.size(), b.decals.size());
  for (std::size_t i = 0; i < a.decals.size(); ++i) {
    const Decal &x = a.decals[i], &y = b.decals[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.type, y.type) << x.name;
    expect_near(x.centre, y.centre, x.name);
    expect_near(x.normal, y.normal, x.name);
    expect_near(x.size, y.size, x.name);
    EXPECT_EQ(x.has_frame, y.has_frame) << x.name;
    expect_material(x.material, y.material, x.name);
    if (x.has_frame) expect_material(x.frame, y.frame, x.name);
  }
}

TEST(WorldGenerator, WorldsReadBackEqualThroughTheStrictReader) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const WorldSpec spec = generate_world(seed);
    const std::string text = world_yaml(spec);
    const World world = parse_world(text, "generated.yaml");  // builds and checks decals too
    expect_equal(spec, world.spec());
    EXPECT_EQ(world_yaml(world.spec()), text);  // written again: the same file
  }
}

TEST(WorldGenerator, DeterministicAndDifferentBySeed) {
  EXPECT_EQ(world_yaml(generate_world(7)), world_yaml(generate_world(7)));
  EXPECT_NE(world_yaml(generate_world(7)), world_yaml(generate_world(8)));
}

TEST(WorldGenerator, FamilyCoversTheNorms) {
  std::set<WorldLayout> layouts;
  std::set<std::string> paints;
  int doubles = 0, unframed = 0, glazed = 0, hung = 0, standing = 0, doors = 0;
  std::set<Door::HandleShape> handles;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const WorldSpec s = generate_world(seed);
    layouts.insert(generated_layout(seed));
    EXPECT_GE(s.doors.size(), 3u) << seed;
    EXPECT_GE(s.extinguishers.size(), 1u) << seed;
    for (const Door& d : s.doors) {
      ++doors;
      EXPECT_GE(d.width, 0.75) << d.name;
      EXPECT_LE(d.width, 1.25) << d.name;
      EXPECT_GE(d.height, 1.95 - 1e-9) << d.name;
      EXPECT_LE(d.height, 2.25) << d.name;
      EXPECT_GE(d.handle_height, 0.9) << d.name;
      EXPECT_LE(d.handle_height, 1.1) << d.name;
      doubles += d.leaves == 2;
      unframed += !d.has_frame;
      glazed += d.glazed;
      handles.insert(d.handle_shape);
      paints.insert(d.leaf.name);
    }
    for (const Extinguisher& x : s.extinguishers) {
      if (x.base.z() == 0.0) {
        ++standing;
      } else {
        ++hung;
        EXPECT_GE(x.base.z(), 0.6);
        EXPECT_LE(x.base.z(), 1.2);
      }
    }
  }
  EXPECT_EQ(layouts.size(), 3u);
  EXPECT_GE(paints.size(), 15u);
  EXPECT_EQ(handles.size(), 3u);
  EXPECT_GT(doubles, doors / 10);
  EXPECT_GT(unframed, doors / 10);
  EXPECT_GT(glazed, doors / 10);
  EXPECT_GT(hung, 5);
  EXPECT_GT(standing, 5);
}

TEST(WorldGenerator, EveryLandmarkCanBeSurveyedAndSomeViewsHoldNone) {
  const World world(generate_world(3));
  const auto poses = landmark_survey_poses(world, 40, 5);
  EXPECT_EQ(poses.size(), 40u);
  const auto free = landmark_free_poses(world, 10, 5);
  EXPECT_EQ(free.size(), 10u);
  const StereoRig rig;
  for (const auto& T : free) EXPECT_TRUE(landmark_truth(world, rig, T * rig.T_robot_left).empty());
}

TEST(WorldGenerator, GlazedDoorShowsGlassOnItsPanelOnly) {
  WorldSpec s = generate_world(1);
  ASSERT_FALSE(s.doors.empty());
  Door& d = s.doors[0];
  d.glazed = true;
  d.glass = Material{"test_glass", {1, 2, 3}, 0.1};
  const World world(s);
  const Eigen::Vector2d u(-d.normal.y(), d.normal.x());
  const auto [lo, hi] = d.glazing(0);
  auto colour_at = [&](double along, double z) {
    const Eigen::Vector2d xy = d.centre + u * along + d.normal * 1.0;
    const auto hit = world.raycast({xy.x(), xy.y(), z}, {-d.normal.x(), -d.normal.y(), 0.0}, 2.0);
    EXPECT_TRUE(hit && hit->kind == SurfaceKind::door_leaf);
    return hit ? hit->colour : Rgb{};
  };
  EXPECT_TRUE(colour_at((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2) == d.glass.colour);
  EXPECT_TRUE(colour_at((lo.x() + hi.x()) / 2, 0.5) == d.leaf.colour);
}

}  // namespace world_generator_test
}  // namespace comap::sim
