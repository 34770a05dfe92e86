#include "world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "config/yaml_fields.h"
#include "test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace world_test {

using config::ConfigError;
using ::testing::HasSubstr;
using testing::kRoomYaml;

std::string error_of(const std::string& yaml) {
  try {
    parse_world(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// The room YAML with the first occurrence of `from` replaced.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = kRoomYaml;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

TEST(ParseWorld, ReadsEveryElement) {
  const World world = parse_world(kRoomYaml, "room.yaml");
  const WorldSpec& s = world.spec();
  EXPECT_EQ(s.name, "room");
  EXPECT_EQ(s.walls.size(), 4u);
  ASSERT_EQ(s.doors.size(), 1u);
  ASSERT_EQ(s.extinguishers.size(), 1u);
  ASSERT_EQ(s.furniture.size(), 1u);
  EXPECT_DOUBLE_EQ(s.ceiling.height, 3.0);
  EXPECT_EQ(s.doors[0].leaf.colour, (Rgb{200, 0, 0}));
  EXPECT_EQ(s.doors[0].frame.name, "white");
  EXPECT_DOUBLE_EQ(s.doors[0].leaf.reflectivity, 0.3);
  EXPECT_TRUE(s.doors[0].normal.isApprox(Eigen::Vector2d(-1, 0)));
  EXPECT_TRUE(s.doors[0].handle_right);
  EXPECT_NEAR(s.furniture[0].yaw, M_PI / 6, 1e-12);
  EXPECT_DOUBLE_EQ(s.extinguishers[0].base.z(), 0.2);
  // 4 walls, door (leaf, 2 jambs, head, 2 handles), crate, extinguisher.
  EXPECT_EQ(world.num_primitives(), 4u + 6u + 1u + 1u);
}

TEST(ParseWorld, UnknownKeyNamesFileKeyAndLine) {
  const std::string yaml = edited("height: 2.0,", "height: 2.0, colr: 3,");
  const std::string error = error_of(yaml);
  EXPECT_THAT(error, HasSubstr("unknown key 'colr'"));
  EXPECT_THAT(error, HasSubstr("door 'door-red'"));
  EXPECT_THAT(error, HasSubstr("bad.yaml:" + std::to_string(line_of(yaml, "colr")) + ":"));

  const std::string top = kRoomYaml + "lights: []\n";
  EXPECT_THAT(error_of(top), HasSubstr("bad.yaml:" + std::to_string(line_of(top, "lights")) +
                                       ":1: world: "
                                       "unknown key 'lights'"));
}

TEST(ParseWorld, MissingRequiredKeyIsAnError) {
  const std::string yaml = edited("radius: 0.1, ", "");
  const std::string error = error_of(yaml);
  EXPECT_THAT(error, HasSubstr("missing required key 'radius'"));
  EXPECT_THAT(error, HasSubstr("extinguisher 'ext'"));
  EXPECT_THAT(error, HasSubstr("bad.yaml:" + std::to_string(line_of(yaml, "name: ext")) + ":"));
  EXPECT_THAT(error_of(edited("ceiling: {height: 3.0, material: white}\n", "")),
              HasSubstr("missing required key 'ceiling'"));
}

TEST(ParseWorld, BadValuesAreErrors) {
  EXPECT_THAT(error_of(edited("material: red}\nfurniture", "material: blue}\nfurniture")),
              HasSubstr("unknown material 'blue'"));
  EXPECT_THAT(error_of(edited("[200, 0, 0]", "[300, 0, 0]")), HasSubstr("0..255"));
  EXPECT_THAT(error_of(edited("radius: 0.1", "radius: -0.1")), HasSubstr("'radius' must be > 0"));
  EXPECT_THAT(error_of(edited("radius: 0.1", "radius: wide")), HasSubstr("must be a number"));
  EXPECT_THAT(error_of(edited("normal: [-1, 0]", "normal: [-1]")), HasSubstr("list of 2"));
  EXPECT_THAT(error_of(edited("ceiling: {height: 3.0", "ceiling: {height: -1.0")),
              HasSubstr("above the floor"));
  EXPECT_THAT(error_of("walls: [\n"), HasSubstr("bad.yaml:"));
  EXPECT_THAT(
      error_of(edited("material: grey}\nceiling", "material: grey, material: red}\nceiling")),
      HasSubstr("duplicate key 'material'"));
}

TEST(LoadWorld, MissingFileNamesThePath) {
  try {
    load_world("/nonexistent/world.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/world.yaml"));
  }
}

class RoomRays : public ::testing::Test {
 protected:
  World world = parse_world(kRoomYaml, "room.yaml");
};

TEST_F(RoomRays, WallAtKnownDistance) {
  // West wall's inside face is x = 0.
  const auto hit = world.raycast({3.0, 2.0, 1.5}, {-1, 0, 0}, 20.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 3.0, 1e-9);
  EXPECT_EQ(hit->kind, SurfaceKind::wall);
  EXPECT_EQ(world.spec().walls[hit->element].name, "west");
  EXPECT_TRUE(hit->normal.isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_DOUBLE_EQ(hit->reflectivity, 0.8);
  // Oblique: the same wall at 60 deg from its normal.
  const Eigen::Vector3d d(-std::cos(M_PI / 3), std::sin(M_PI / 3), 0.0);
  const auto oblique = world.raycast({3.0, 0.5, 1.5}, d, 20.0);
  ASSERT_TRUE(oblique);
  EXPECT_NEAR(oblique->distance, 6.0, 1e-9);
  EXPECT_FALSE(world.raycast({3.0, 2.0, 1.5}, {-1, 0, 0}, 2.99));
}

TEST_F(RoomRays, FloorAndCeiling) {
  const auto down = world.raycast({3.0, 3.0, 1.0}, {0, 0, -1}, 20.0);
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->distance, 1.0, 1e-12);
  EXPECT_EQ(down->kind, SurfaceKind::floor);
  EXPECT_EQ(down->colour, (Rgb{128, 128, 128}));
  const Eigen::Vector3d up = Eigen::Vector3d(1, 0, 1).normalized();
  const auto ceiling = world.raycast({3.0, 3.0, 1.0}, up, 20.0);
  ASSERT_TRUE(ceiling);
  EXPECT_NEAR(ceiling->distance, 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(ceiling->kind, SurfaceKind::ceiling);
  EXPECT_TRUE(ceiling->normal.isApprox(Eigen::Vector3d(0, 0, -1)));
}

TEST_F(RoomRays, FloorOrCeilingHitIsThePlaneAloneWithinTheFootprint) {
  const auto plane_hit = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double range) {
    return world.floor_or_ceiling_hit(o, d, d.cwiseInverse(), range);
  };
  const auto down = plane_hit({3.0, 3.0, 1.0}, {0, 0, -1}, 20.0);
  ASSERT_TRUE(down);
  EXPECT_DOUBLE_EQ(down->distance, 1.0);
  EXPECT_EQ(down->kind, SurfaceKind::floor);
  EXPECT_EQ(down->normal, Eigen::Vector3d(0, 0, 1));
  const Eigen::Vector3d up = Eigen::Vector3d(1, 0, 1).normalized();
  const auto ceiling = plane_hit({3.0, 3.0, 1.0}, up, 20.0);
  ASSERT_TRUE(ceiling);
  EXPECT_NEAR(ceiling->distance, 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(ceiling->kind, SurfaceKind::ceiling);
  EXPECT_EQ(ceiling->normal, Eigen::Vector3d(0, 0, -1));
  // A horizontal ray meets neither; beyond max_range or outside the footprint is no hit.
  EXPECT_FALSE(plane_hit({3.0, 3.0, 1.0}, {1, 0, 0}, 20.0));
  EXPECT_FALSE(plane_hit({3.0, 3.0, 1.0}, {0, 0, -1}, 0.999));
  EXPECT_TRUE(plane_hit({3.0, 3.0, 1.0}, {0, 0, -1}, 1.0));
  EXPECT_FALSE(plane_hit({-1.0, 3.0, 1.0}, {0, 0, -1}, 20.0));
  EXPECT_FALSE(plane_hit({9.0, 3.0, 1.0}, up, 20.0));  // the ceiling at x = 11, past the room
  // It ignores the solids: the floor under the wall's ray is still found.
  const Eigen::Vector3d towards_wall = Eigen::Vector3d(-1, 0, -1).normalized();
  const auto wall = world.raycast({0.5, 2.0, 1.5}, towards_wall, 20.0);
  ASSERT_TRUE(wall);
  EXPECT_EQ(wall->kind, SurfaceKind::wall);
  EXPECT_FALSE(plane_hit({0.5, 2.0, 1.5}, towards_wall, 20.0));  // the floor at x = -1
  const auto floor = plane_hit({1.6, 2.0, 1.5}, towards_wall, 20.0);
  ASSERT_TRUE(floor);
  EXPECT_NEAR(floor->distance, 1.5 * std::sqrt(2.0), 1e-12);
}

TEST_F(RoomRays, DoorLeafFrameAndHandle) {
  // The east wall's inside face is x = 10; the leaf stands 1 cm proud of it.
  const auto leaf = world.raycast({6.0, 3.0, 1.5}, {1, 0, 0}, 20.0);
  ASSERT_TRUE(leaf);
  EXPECT_EQ(leaf->kind, SurfaceKind::door_leaf);
  EXPECT_EQ(leaf->element, 0);
  EXPECT_NEAR(leaf->distance, 4.0 - Door::kLeafProud, 1e-9);
  EXPECT_EQ(leaf->colour, (Rgb{200, 0, 0}));
  // A jamb is 2 cm proud, just outside the leaf's width.
  const auto jamb = world.raycast({6.0, 3.0 + 0.5 + 0.03, 1.0}, {1, 0, 0}, 20.0);
  ASSERT_TRUE(jamb);
  EXPECT_EQ(jamb->kind, SurfaceKind::door_frame);
  EXPECT_NEAR(jamb->distance, 4.0 - Door::kFrameProud, 1e-9);
  // Beside the frame: plain wall.
  const auto wall = world.raycast({6.0, 3.0 + 0.7, 1.0}, {1, 0, 0}, 20.0);
  ASSERT_TRUE(wall);
  EXPECT_EQ(wall->kind, SurfaceKind::wall);
  EXPECT_NEAR(wall->distance, 4.0, 1e-9);
  // Handle on the right seen from the front (the door faces -x, so right is -y).
  const Door& door = world.spec().doors[0];
  const auto corners = door.corners(0.0);
  EXPECT_NEAR(corners[0].y(), 3.5, 1e-12);  // bottom-left seen from the front is +y
  EXPECT_NEAR(corners[1].y(), 2.5, 1e-12);
  EXPECT_NEAR(corners[2].z(), 2.0, 1e-12);
  EXPECT_NEAR(corners[0].x(), 10.0 - Door::kLeafProud, 1e-12);
  const auto handle = world.raycast({6.0, 3.0 - 0.38, Door::kHandleHeight}, {1, 0, 0}, 20.0);
  ASSERT_TRUE(handle);
  EXPECT_EQ(handle->kind, SurfaceKind::door_handle);
  EXPECT_NEAR(handle->distance, 4.0 - Door::kLeafProud - 0.05, 1e-9);
}

TEST_F(RoomRays, Cylinder) {
  // Extinguisher: axis (5, 1), radius 0.1, z 0.2..0.7.
  const auto side = world.raycast({5.0, 3.0, 0.5}, {0, -1, 0}, 20.0);
  ASSERT_TRUE(side);
  EXPECT_EQ(side->kind, SurfaceKind::extinguisher);
  EXPECT_NEAR(side->distance, 1.9, 1e-9);
  EXPECT_TRUE(side->normal.isApprox(Eigen::Vector3d(0, 1, 0)));
  // Off-centre: x offset 0.06 hits at y = 1 + sqrt(0.01 - 0.0036).
  const auto off = world.raycast({5.06, 3.0, 0.5}, {0, -1, 0}, 20.0);
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->distance, 2.0 - std::sqrt(0.01 - 0.0036), 1e-9);
  EXPECT_NEAR(off->normal.norm(), 1.0, 1e-12);
  // From above onto the top cap.
  const auto cap = world.raycast({5.02, 1.0, 2.0}, {0, 0, -1}, 20.0);
  ASSERT_TRUE(cap);
  EXPECT_EQ(cap->kind, SurfaceKind::extinguisher);
  EXPECT_NEAR(cap->distance, 1.3, 1e-9);
  EXPECT_TRUE(cap->normal.isApprox(Eigen::Vector3d(0, 0, 1)));
  // Under it (it hangs at 0.2 m) the ray passes on to the south wall.
  const auto under = world.raycast({5.0, 3.0, 0.1}, {0, -1, 0}, 20.0);
  ASSERT_TRUE(under);
  EXPECT_EQ(under->kind, SurfaceKind::wall);
}

TEST_F(RoomRays, YawedBox) {
  // Crate at (2, 5), 0.6 x 0.4, yaw 30 deg: along its local -y normal the face is 0.2 away.
  const double yaw = M_PI / 6;
  const Eigen::Vector3d local_y(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d origin = Eigen::Vector3d(2.0, 5.0, 0.25) - 1.0 * local_y;
  const auto hit = world.raycast(origin, local_y, 20.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, SurfaceKind::furniture);
  EXPECT_NEAR(hit->distance, 0.8, 1e-9);
  EXPECT_TRUE(hit->normal.isApprox(-local_y, 1e-9));
}

TEST_F(RoomRays, AgreesWithBruteForceSampling) {
  // Every ray's hit point lies on a surface and nothing lies between origin and hit.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.3, 9.7), uy(0.3, 5.7), uz(0.1, 2.9), a(-1, 1);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d o(ux(rng), uy(rng), uz(rng));
    if (world.inside_solid(o)) continue;
    const Eigen::Vector3d d = Eigen::Vector3d(a(rng), a(rng), a(rng)).normalized();
    const auto hit = world.raycast(o, d, 30.0);
    ASSERT_TRUE(hit) << "closed room";
    ++hits;
    EXPECT_LT(world.distance_to_surface(hit->point), 1e-6);
    for (double t = 0.01; t < hit->distance - 0.01; t += 0.01)
      ASSERT_FALSE(world.inside_solid(o + t * d)) << i << " t=" << t;
  }
  EXPECT_GT(hits, 1500);
}

TEST_F(RoomRays, DistanceToSurface) {
  EXPECT_NEAR(world.distance_to_surface({3.0, 2.0, 1.5}), 1.5, 1e-12);     // floor/ceiling
  EXPECT_NEAR(world.distance_to_surface({0.4, 2.0, 1.5}), 0.4, 1e-12);     // west wall
  EXPECT_NEAR(world.distance_to_surface({-0.05, 2.0, 1.5}), 0.05, 1e-12);  // inside it
  EXPECT_NEAR(world.distance_to_surface({5.0, 1.3, 0.5}), 0.2, 1e-12);     // cylinder side
  EXPECT_NEAR(world.distance_to_surface({5.0, 1.0, 0.4}), 0.1, 1e-12);     // inside cylinder
}

TEST_F(RoomRays, SurfaceSamplesSkipBuriedFaces) {
  const auto samples = world.sample_surfaces(0.05);
  ASSERT_FALSE(samples.empty());
  std::size_t floor = 0, leaf = 0;
  for (const SurfacePoint& s : samples) {
    const Eigen::Vector3d p = s.position.cast<double>();
    ASSERT_LT(world.distance_to_surface(p), 1e-5);
    ASSERT_FALSE(world.inside_solid(p + 0.003 * s.normal.cast<double>()));
    ASSERT_GE(p.x(), -1e-3);  // outside faces of the outer walls are dropped
    ASSERT_LE(p.x(), 10.0 + 0.03);
    if (s.kind == SurfaceKind::floor) ++floor;
    if (s.kind == SurfaceKind::door_leaf) ++leaf;
  }
  // Floor: 200 x 120 lattice minus the crate's and nothing else's footprint.
  EXPECT_GT(floor, 200u * 120u - 150u);
  EXPECT_LT(floor, 200u * 120u);
  // The leaf's front face (1 m x 2 m) only; its back is outside the footprint.
  EXPECT_NEAR(static_cast<double>(leaf), 20.0 * 40.0, 20.0 * 4.0);
}

// A yaw of 1e30 deg counted its quarter turns as static_cast<long>(1.1e28): undefined
// behaviour, in practice "axis-aligned, no turn". The yaw is now reduced to one turn first,
// so the box is the box turned by that remainder.
TEST(ParseWorld, AHugeYawIsReducedToOneTurnInsteadOfOverflowingTheQuarterCount) {
  const World world = parse_world(edited("yaw_deg: 30", "yaw_deg: 1e30"), "room.yaml");
  const double yaw = std::remainder(1e30 * M_PI / 180.0, 2 * M_PI);
  const Eigen::Vector3d local_y(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d origin = Eigen::Vector3d(2.0, 5.0, 0.25) - 1.0 * local_y;
  const auto hit = world.raycast(origin, local_y, 20.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, SurfaceKind::furniture);
  EXPECT_NEAR(hit->distance, 0.8, 1e-9);
  EXPECT_TRUE(hit->normal.isApprox(-local_y, 1e-9));
}

// Coordinates far from the origin made the grid's cell counts overflow int (undefined
// behaviour) or ask for billions of cells; now an error naming the element.
TEST(ParseWorld, ACoordinateBeyondTheWorldExtentIsAnErrorNamingTheElement) {
  EXPECT_THAT(error_of(edited("from: [-0.1, -0.1], to: [10.1, -0.1]",
                              "from: [-0.1, -0.1], to: [1e12, -0.1]")),
              HasSubstr("bad.yaml: world: wall 'south' reaches beyond 100000 m"));
  EXPECT_THAT(error_of(edited("max: [10, 6]", "max: [1e7, 6]")),
              HasSubstr("the footprint, floor or ceiling reaches beyond"));
  // Beyond float range the field reader refuses it first, naming the key.
  EXPECT_THAT(error_of(edited("max: [10, 6]", "max: [1e300, 6]")),
              HasSubstr("footprint: key 'max' is out of range"));
  EXPECT_THAT(error_of(edited("base: [5.0, 1.0, 0.2]", "base: [5.0, 1.0, -1e9]")),
              HasSubstr("extinguisher 'ext' reaches beyond"));
}

// A 90 km square world asked for 180000 x 180000 half-metre cells (bad_alloc); the grid's
// cells now grow with the world so it stays within 1024 x 1024.
TEST(ParseWorld, AWorldOfTensOfKilometresBuildsABoundedGrid) {
  const World world = parse_world(edited("max: [10, 6]", "max: [90000, 90000]"), "room.yaml");
  const auto hit = world.raycast({5.0, 1.5, 1.5}, {1.0, 0.0, 0.0}, 20.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 5.0, 1e-9);  // the east wall's inner face at x = 10
}

// Walls hundreds of metres thick (a fuzzed world) span the whole 1024 x 1024 grid; the grid's
// lists are built in two passes over the solids, and rays still meet the right face.
TEST(ParseWorld, WallsHundredsOfMetresThickSpanTheGridAndRaysMeetTheirFaces) {
  const World world = parse_world(
      edited("to: [10.1, -0.1], thickness: 0.2", "to: [10.1, -0.1], thickness: 812"), "thick.yaml");
  EXPECT_TRUE(world.inside_solid({5.0, 3.0, 1.0}));  // the room lies inside the south wall
  const auto hit = world.raycast({5.0, 500.0, 1.5}, {0.0, -1.0, 0.0}, 200.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, SurfaceKind::wall);
  EXPECT_NEAR(hit->distance, 500.0 - (-0.1 + 406.0), 1e-6);  // the wall's north face
}

// Many solids each as large as the world: more (cell, solid) entries than the grid holds is
// an error naming the file, before any memory is taken for them.
TEST(ParseWorld, SolidsCoveringMoreGridCellsThanTheLimitAreAnError) {
  std::string boxes;
  for (int i = 0; i < 20; ++i)
    boxes += "  - {name: slab-" + std::to_string(i) +
             ", centre: [5, 3], size: [1000, 1000, 0.5], material: dark}\n";
  const std::string message = error_of(edited("furniture:\n", "furniture:\n" + boxes));
  EXPECT_THAT(message, HasSubstr("bad.yaml"));
  EXPECT_THAT(message, HasSubstr("grid cells"));
}

TEST(World, RejectsImpossibleGeometry) {
  WorldSpec spec;
  spec.footprint_max = {1, 1};
  spec.ceiling.height = 0.0;
  EXPECT_THROW(World{spec}, std::invalid_argument);
  spec.ceiling.height = 2.0;
  EXPECT_NO_THROW(World{spec});
  spec.walls.push_back(Wall{"w", {0, 0}, {0, 0}, 0.1, 0.0, {}});
  EXPECT_THROW(World{spec}, std::invalid_argument);
}

}  // namespace world_test
}  // namespace comap::sim

namespace comap::sim {
namespace world_test {

// The test room with a bin, a poster on the west wall and a framed window on the south wall.
const std::string kDecorated =
    testing::kRoomYaml +
    R"(  - {name: bin, shape: cylinder, centre: [8.0, 1.0], radius: 0.2, height: 0.4, material: red}
decals:
  - {name: poster, type: poster, centre: [0.0, 3.0, 1.5], normal: [1, 0], size: [0.6, 0.8],
     material: red}
  - {name: window, type: window, centre: [5.0, 0.0, 1.6], normal: [0, 1], size: [1.2, 1.0],
     material: white, frame_material: dark}
)";

TEST(WorldDecor, CylinderFurnitureAndDecalsParse) {
  const World world = parse_world(kDecorated, "decorated.yaml");
  const WorldSpec& s = world.spec();
  ASSERT_EQ(s.furniture.size(), 2u);
  EXPECT_TRUE(s.furniture[1].cylinder);
  EXPECT_TRUE(s.furniture[1].size.isApprox(Eigen::Vector3d(0.4, 0.4, 0.4)));
  ASSERT_EQ(s.decals.size(), 2u);
  EXPECT_EQ(s.decals[0].type, Decal::Type::poster);
  EXPECT_FALSE(s.decals[0].has_frame);
  EXPECT_EQ(s.decals[1].type, Decal::Type::window);
  EXPECT_TRUE(s.decals[1].has_frame);
  EXPECT_EQ(s.decals[1].frame.name, "dark");
  EXPECT_STREQ(to_string(Decal::Type::window), "window");
  // One more primitive (the bin); decals add no geometry.
  EXPECT_EQ(world.num_primitives(), 4u + 6u + 1u + 1u + 1u);
  // Corners: bottom-left, bottom-right, top-right, top-left seen from the front (+x).
  const auto c = s.decals[0].corners();
  EXPECT_TRUE(c[0].isApprox(Eigen::Vector3d(0.0, 3.3, 1.1)));
  EXPECT_TRUE(c[2].isApprox(Eigen::Vector3d(0.0, 2.7, 1.9)));
}

TEST(WorldDecor, BinIsAnUprightCylinder) {
  const World world = parse_world(kDecorated, "decorated.yaml");
  const auto side = world.raycast({8.0, 3.0, 0.2}, {0, -1, 0}, 20.0);
  ASSERT_TRUE(side);
  EXPECT_EQ(side->kind, SurfaceKind::furniture);
  EXPECT_EQ(side->element, 1);
  EXPECT_NEAR(side->distance, 1.8, 1e-9);
  EXPECT_EQ(side->decal, -1);
  const auto over = world.raycast({8.0, 3.0, 0.5}, {0, -1, 0}, 20.0);
  ASSERT_TRUE(over);
  EXPECT_EQ(over->kind, SurfaceKind::wall);
  EXPECT_NEAR(world.distance_to_surface({8.0, 1.4, 0.3}), 0.2, 1e-12);
  EXPECT_TRUE(world.inside_solid({8.0, 1.1, 0.2}));
}

TEST(WorldDecor, DecalsColourTheWallButKeepItsGeometry) {
  const World plain = parse_world(testing::kRoomYaml, "room.yaml");
  const World world = parse_world(kDecorated, "decorated.yaml");
  // On the poster: the wall's distance and normal, the poster's colour and reflectivity.
  const auto poster = world.raycast({4.0, 3.1, 1.6}, {-1, 0, 0}, 20.0);
  const auto wall = plain.raycast({4.0, 3.1, 1.6}, {-1, 0, 0}, 20.0);
  ASSERT_TRUE(poster && wall);
  EXPECT_EQ(poster->kind, SurfaceKind::wall);
  EXPECT_EQ(poster->element, wall->element);
  EXPECT_DOUBLE_EQ(poster->distance, wall->distance);
  EXPECT_EQ(poster->decal, 0);
  EXPECT_EQ(poster->colour, (Rgb{200, 0, 0}));
  EXPECT_DOUBLE_EQ(poster->reflectivity, 0.3);
  EXPECT_EQ(wall->decal, -1);
  // Beside the poster, and on the wall's other (outside) face: plain wall.
  const auto beside = world.raycast({4.0, 3.4, 1.6}, {-1, 0, 0}, 20.0);
  ASSERT_TRUE(beside);
  EXPECT_EQ(beside->decal, -1);
  EXPECT_EQ(beside->colour, (Rgb{250, 250, 250}));
  const auto outside = world.raycast({-1.0, 3.0, 1.5}, {1, 0, 0}, 20.0);
  ASSERT_TRUE(outside);
  EXPECT_EQ(outside->decal, -1);
  // The window: glass in the middle of a pane, the frame at its edge and on the cross.
  const auto glass = world.raycast({4.7, 2.0, 1.85}, {0, -1, 0}, 20.0);
  ASSERT_TRUE(glass);
  EXPECT_EQ(glass->decal, 1);
  EXPECT_EQ(glass->colour, (Rgb{250, 250, 250}));
  const auto frame = world.raycast({5.58, 2.0, 1.85}, {0, -1, 0}, 20.0);
  const auto bar = world.raycast({5.0, 2.0, 1.85}, {0, -1, 0}, 20.0);
  ASSERT_TRUE(frame && bar);
  EXPECT_EQ(frame->colour, (Rgb{10, 10, 10}));
  EXPECT_EQ(bar->colour, (Rgb{10, 10, 10}));
  EXPECT_DOUBLE_EQ(bar->reflectivity, 0.05);
}

TEST(WorldDecor, BadShapesAndDecalsAreErrors) {
  const auto error = [](const std::string& yaml) {
    try {
      parse_world(yaml, "bad.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto with = [](const std::string& from, const std::string& to) {
    std::string text = kDecorated;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  EXPECT_THAT(error(with("shape: cylinder,", "shape: cone,")), HasSubstr("'box' or 'cylinder'"));
  EXPECT_THAT(error(with("radius: 0.2,", "size: [1, 1, 1],")),
              HasSubstr("a cylinder takes 'radius' and 'height', not 'size'"));
  EXPECT_THAT(
      error(with("size: [0.6, 0.4, 0.5], yaw_deg: 30,", "size: [0.6, 0.4, 0.5], radius: 1,")),
      HasSubstr("a box takes 'size', not 'radius'"));
  EXPECT_THAT(error(with("type: poster", "type: mural")), HasSubstr("'poster' or 'window'"));
  EXPECT_THAT(error(with("type: poster,", "type: poster, colour: [1, 2, 3],")),
              HasSubstr("unknown key 'colour'"));
  EXPECT_THAT(error(with("material: red}\n  - {name: window", "}\n  - {name: window")),
              HasSubstr("missing required key 'material'"));
  // Off the wall (floating 10 cm in front of it), or hanging past the wall's top, or over
  // the door's proud frame: not flat on a face.
  EXPECT_THAT(error(with("centre: [0.0, 3.0, 1.5]", "centre: [0.1, 3.0, 1.5]")),
              HasSubstr("decal 'poster' does not lie flat on a wall or furniture face"));
  EXPECT_THAT(error(with("centre: [0.0, 3.0, 1.5]", "centre: [0.0, 3.0, 2.8]")),
              HasSubstr("bad.yaml: world: decal 'poster' does not lie flat"));
  EXPECT_THAT(error(with("centre: [5.0, 0.0, 1.6], normal: [0, 1]",
                         "centre: [10.0, 2.6, 1.6], normal: [-1, 0]")),
              HasSubstr("decal 'window' does not lie flat"));
  EXPECT_THAT(error(with("size: [1.2, 1.0]", "size: [0.12, 1.0]")),
              HasSubstr("wider and taller than three frame widths"));
}

// The office's distractors change only the rays that meet them: every ray of every RoSi
// station that misses them hits the same surface, at the same distance, in the same colour
// as in the office without them.
TEST(WorldDecor, OfficeDistractorsChangeOnlyTheirOwnRays) {
  const std::string path = std::string(COMAP_SOURCE_ROOT) + "/sim/worlds/office.yaml";
  const WorldSpec full = parse_world_spec(config::read_text_file(path), path);
  WorldSpec bare = full;
  bare.decals.clear();
  const std::set<std::string> added = {"locker-corridor", "bin-corridor", "bin-b"};
  bare.furniture.erase(std::remove_if(bare.furniture.begin(), bare.furniture.end(),
                                      [&](const Furniture& f) { return added.count(f.name) > 0; }),
                       bare.furniture.end());
  ASSERT_EQ(bare.furniture.size() + added.size(), full.furniture.size());
  const World with(full), without(bare);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.3, 19.7), uy(0.3, 9.7), uz(0.2, 2.4), a(-1, 1);
  int same = 0, changed = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d o(ux(rng), uy(rng), uz(rng));
    if (with.inside_solid(o)) continue;
    const Eigen::Vector3d d = Eigen::Vector3d(a(rng), a(rng), a(rng)).normalized();
    const auto h1 = with.raycast(o, d, 8.0);
    const auto h0 = without.raycast(o, d, 8.0);
    const bool new_object =
        h1 && (h1->decal >= 0 || (h1->kind == SurfaceKind::furniture &&
                                  added.count(full.furniture[h1->element].name) > 0));
    if (new_object) {
      ++changed;
      continue;
    }
    ASSERT_EQ(h0.has_value(), h1.has_value()) << i;
    if (!h1) continue;
    ++same;
    ASSERT_EQ(h1->kind, h0->kind) << i;
    ASSERT_EQ(h1->element, h0->element) << i;
    ASSERT_EQ(h1->distance, h0->distance) << i;
    ASSERT_EQ(h1->colour, h0->colour) << i;
    ASSERT_EQ(h1->reflectivity, h0->reflectivity) << i;
  }
  EXPECT_GT(same, 15000);
  EXPECT_GT(changed, 50);
}

}  // namespace world_test
}  // namespace comap::sim
