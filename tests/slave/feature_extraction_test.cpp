// Algorithm 1 and 2 on simulated RoSi scans of small worlds with known doors: the door is
// found at 2, 5 and 8 m with its true size and centre, also seen from the side; a wide band
// and a door beyond 8 m are rejected for the right reason.
//
// The colour here is that of the surface each beam hits (what a camera on the scanner's
// axis would see), dimmed by a Lambert term and seeded noise like a real camera image; the
// camera projection itself is tested in range_texture_test.cpp.
#include "feature_extraction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "camera_renderer.h"
#include "feature_model.h"
#include "random.h"
#include "range_texture.h"
#include "rosi_simulator.h"
#include "world.h"
#include "world_reader.h"

namespace comap::slave {
namespace feature_extraction_test {

// A 24 m x 8 m hall, ceiling 2.6 m, a red door (0.9 x 2.05) in the west wall facing +x,
// optional extras (a red band on the south wall, an extinguisher).
std::string hall_yaml(const std::string& extras = "") {
  return R"(name: hall
footprint: {min: [0, 0], max: [24, 8]}
materials:
  plaster: {colour: [235, 232, 225], reflectivity: 0.8}
  carpet: {colour: [80, 85, 95], reflectivity: 0.25}
  tile: {colour: [245, 245, 240], reflectivity: 0.85}
  red: {colour: [180, 30, 35], reflectivity: 0.35}
  white: {colour: [240, 240, 240], reflectivity: 0.8}
  steel: {colour: [200, 200, 205], reflectivity: 0.9}
  ext_red: {colour: [200, 20, 20], reflectivity: 0.55}
floor: {height: 0.0, material: carpet}
ceiling: {height: 2.6, material: tile}
walls:
  - {name: south, from: [-0.06, -0.06], to: [24.06, -0.06], thickness: 0.12, material: plaster}
  - {name: north, from: [-0.06, 8.06], to: [24.06, 8.06], thickness: 0.12, material: plaster}
  - {name: west, from: [-0.06, -0.06], to: [-0.06, 8.06], thickness: 0.12, material: plaster}
  - {name: east, from: [24.06, -0.06], to: [24.06, 8.06], thickness: 0.12, material: plaster}
doors:
  - {name: door, centre: [-0.06, 4.0], normal: [1, 0], width: 0.9, height: 2.05,
     wall_thickness: 0.12, handle: right, material: red, frame_material: white,
     handle_material: steel}
)" + extras;
}

// A sensor at `position` looking horizontally at `target` (x = optical axis, z up).
Eigen::Isometry3d looking_at(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  Eigen::Vector3d x = target - position;
  x.z() = 0.0;
  x.normalize();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position;
  return T;
}

// Colours every return with the colour of the surface its beam hits, shaded like a camera
// image: Lambert-ish factor 0.65 + 0.35 cos(incidence) and 3 grey levels of noise.
void colour_from_world(const sim::World& world, const Eigen::Isometry3d& T_world_sensor,
                       range::RangeImage& image, std::uint64_t seed) {
  const std::size_t n = image.size();
  image.colours_rgb.assign(3 * n, 0);
  image.colour_seen.assign(n, 0);
  const Eigen::Matrix3d R = T_world_sensor.linear();
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.cols + c;
      if (!(image.ranges[i] > 0.0f)) continue;
      const Eigen::Vector3d dir =
          R * range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]).cast<double>();
      const auto hit = world.raycast(T_world_sensor.translation(), dir.normalized(), 50.0);
      if (!hit) continue;
      const double shade = 0.65 + 0.35 * std::abs(hit->normal.dot(dir.normalized()));
      sim::Rng rng(sim::derive_seed(seed, i));
      const double rgb[3] = {double(hit->colour.r), double(hit->colour.g), double(hit->colour.b)};
      for (int ch = 0; ch < 3; ++ch)
        image.colours_rgb[3 * i + ch] = static_cast<std::uint8_t>(
            std::clamp(std::lround(rgb[ch] * shade + 3.0 * rng.normal()), 0L, 255L));
      image.colour_seen[i] = 1;
    }
}

struct Scene {
  sim::World world;
  Eigen::Isometry3d T_world_sensor;
  range::RangeImage image;
};

Scene scan_of(const std::string& yaml, const Eigen::Isometry3d& T_world_sensor,
              double max_range = 8.0, std::uint64_t seed = 7) {
  Scene s{sim::parse_world(yaml, "hall.yaml"), T_world_sensor, {}};
  range::RosiModel model;
  model.max_range = max_range;
  s.image = sim::simulate_scan(s.world, model, T_world_sensor, sim::ScanNoise{}, seed);
  colour_from_world(s.world, T_world_sensor, s.image, seed + 1);
  return s;
}

std::vector<FeatureModel> shipped_models() {
  return load_feature_models(std::string(COMAP_SOURCE_ROOT) + "/slave/models/features.yaml");
}

// The region whose centre is nearest `at`, among accepted and rejected.
const RegionReport* region_near(const FeatureExtraction& result, const Eigen::Vector3d& at,
                                double within = 0.3) {
  const RegionReport* best = nullptr;
  double best_d = within;
  for (const auto* list : {&result.accepted, &result.rejected})
    for (const RegionReport& r : *list) {
      const double d = (r.centre_world - at).norm();
      if (d < best_d) {
        best_d = d;
        best = &r;
      }
    }
  return best;
}

void expect_true_door(const Scene& s, const FeatureExtraction& result, const char* what) {
  const sim::Door& door = s.world.spec().doors[0];
  const Eigen::Vector3d centre = door.face_centre(0.0);
  const RegionReport* near = region_near(result, centre);
  ASSERT_EQ(result.features.size(), 1u)
      << what << ": " << (near ? near->detail : std::string("no region near the door"));
  const scan::Feature& f = result.features[0];
  EXPECT_EQ(f.feature_class, "door");
  const double dw = f.size.x() - door.width, dh = f.size.y() - door.height;
  const double dc = (f.centre - centre).norm();
  std::printf(
      "[ measured ] %s: size %.3f x %.3f (error %+.3f, %+.3f) m, centre error %.3f m, "
      "view %.1f deg, distance %.2f m, confidence %.2f\n",
      what, f.size.x(), f.size.y(), dw, dh, dc, result.accepted[0].view_angle * 180 / M_PI,
      result.accepted[0].distance, f.confidence);
  EXPECT_LE(std::abs(dw), 0.05) << what;
  EXPECT_LE(std::abs(dh), 0.05) << what;
  EXPECT_LE(dc, 0.05) << what;
  // Normal towards the sensor, corners in order TL, TR, BR, BL as seen from the sensor.
  const Eigen::Vector3d front(door.normal.x(), door.normal.y(), 0.0);
  EXPECT_GT(f.normal.dot(front), 0.99);
  const auto truth = door.corners(0.0);  // BL, BR, TR, TL from the front
  const std::array<Eigen::Vector3d, 4> expected{truth[3], truth[2], truth[1], truth[0]};
  for (int k = 0; k < 4; ++k) EXPECT_LE((f.corners[k] - expected[k]).norm(), 0.08) << k;
  EXPECT_GT(f.confidence, 0.3f);
  EXPECT_LE(f.confidence, 1.0f);
}

class DoorAtDistance : public ::testing::TestWithParam<double> {};

TEST_P(DoorAtDistance, FoundWithTrueSizeAndCentre) {
  const double d = GetParam();
  const Eigen::Vector3d face(0.01, 4.0, 1.025);
  const Eigen::Isometry3d T = looking_at({0.01 + d, 4.0, 0.6}, face);
  // A door 8 m away reaches 8.14 m at its top corners: the sensor's range must go beyond.
  const Scene s = scan_of(hall_yaml(), T, 12.0);
  const FeatureExtractor extractor(shipped_models());
  const FeatureExtraction result = extractor.extract(s.image, s.T_world_sensor);
  char what[32];
  std::snprintf(what, sizeof what, "door at %.0f m", d);
  expect_true_door(s, result, what);
}

INSTANTIATE_TEST_SUITE_P(Distances, DoorAtDistance, ::testing::Values(2.0, 5.0, 8.0),
                         [](const auto& info) {
                           return std::to_string(static_cast<int>(info.param)) + "m";
                         });

TEST(FeatureExtraction, DoorSeenFromTheSideIsRotatedToTheFront) {
  const Eigen::Vector3d face(0.01, 4.0, 1.025);
  const double angle = 40.0 * M_PI / 180.0;
  const Eigen::Vector3d at = face + 5.0 * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0);
  const Scene s = scan_of(hall_yaml(), looking_at({at.x(), at.y(), 0.6}, face));
  const FeatureExtraction result =
      FeatureExtractor(shipped_models()).extract(s.image, s.T_world_sensor);
  expect_true_door(s, result, "door at 5 m, 40 deg");
  ASSERT_EQ(result.accepted.size(), 1u);
  EXPECT_NEAR(result.accepted[0].view_angle, angle, 3.0 * M_PI / 180.0);
}

TEST(FeatureExtraction, DoorAtTenMetresIsRejectedForItsDistance) {
  const Eigen::Vector3d face(0.01, 4.0, 1.025);
  const Scene s = scan_of(hall_yaml(), looking_at({10.01, 4.0, 0.6}, face), 12.0);
  const FeatureExtraction result =
      FeatureExtractor(shipped_models()).extract(s.image, s.T_world_sensor);
  EXPECT_TRUE(result.features.empty());
  const RegionReport* door = region_near(result, face);
  ASSERT_NE(door, nullptr);
  EXPECT_EQ(door->rejection, RegionRejection::distance) << door->detail;
  EXPECT_EQ(door->model, "door-red");
  EXPECT_NEAR(door->distance, 10.0, 0.1);
  std::printf("[ measured ] door at 10 m: %s (%s)\n", to_string(door->rejection),
              door->detail.c_str());
}

TEST(FeatureExtraction, WideBandIsRejectedAsWiderThanTall) {
  // A red band 3 m wide, 0.5 m tall, 1 cm proud of the south wall; the sensor faces it.
  const std::string band =
      "furniture:\n  - {name: band, centre: [12.0, 0.005], size: [3.0, 0.01, 0.5], base: 1.0, "
      "material: red}\n";
  const Eigen::Vector3d face(12.0, 0.01, 1.25);
  const Scene s = scan_of(hall_yaml(band), looking_at({12.0, 4.0, 0.6}, face));
  const FeatureExtraction result =
      FeatureExtractor(shipped_models()).extract(s.image, s.T_world_sensor);
  EXPECT_TRUE(result.features.empty());
  const RegionReport* region = region_near(result, face);
  ASSERT_NE(region, nullptr);
  EXPECT_EQ(region->rejection, RegionRejection::wider_than_tall) << region->detail;
  EXPECT_NEAR(region->width, 3.0, 0.1);
  EXPECT_NEAR(region->height, 0.5, 0.05);
}

TEST(FeatureExtraction, DoorSizedCabinetIsNotADoor) {
  // A red cabinet of a door's size standing 0.45 m out of the south wall, seen head on: its
  // front looks like the door model, but the wall around it is 0.45 m behind.
  const std::string cabinet =
      "furniture:\n  - {name: cabinet, centre: [12.0, 0.225], size: [0.9, 0.45, 2.05], "
      "material: red}\n";
  const Eigen::Vector3d face(12.0, 0.45, 1.025);
  const Scene s = scan_of(hall_yaml(cabinet), looking_at({12.0, 4.5, 0.6}, face));
  const FeatureExtraction result =
      FeatureExtractor(shipped_models()).extract(s.image, s.T_world_sensor);
  EXPECT_TRUE(result.features.empty());
  const RegionReport* region = region_near(result, face);
  ASSERT_NE(region, nullptr);
  EXPECT_EQ(region->rejection, RegionRejection::not_flush) << region->detail;
  EXPECT_NEAR(region->width, 0.9, 0.05);
  EXPECT_NEAR(region->height, 2.05, 0.05);
}

TEST(FeatureExtraction, ExtinguisherIsFound) {
  const std::string extinguisher =
      "extinguishers:\n  - {name: ext, base: [6.0, 0.10, 0.3], radius: 0.08, height: 0.55, "
      "material: ext_red}\n";
  const Eigen::Vector3d centre(6.0, 0.1, 0.575);
  const Scene s = scan_of(hall_yaml(extinguisher), looking_at({6.0, 3.0, 0.6}, centre));
  const FeatureExtraction result =
      FeatureExtractor(shipped_models()).extract(s.image, s.T_world_sensor);
  ASSERT_EQ(result.features.size(), 1u);
  const scan::Feature& f = result.features[0];
  EXPECT_EQ(f.feature_class, "fire_extinguisher");
  EXPECT_NEAR(f.size.x(), 0.16, 0.04);
  EXPECT_NEAR(f.size.y(), 0.55, 0.05);
  // The front face of the cylinder lies between its axis and its front (radius 8 cm).
  EXPECT_LE((f.centre - centre).norm(), 0.08);
}

// ---- The whole slave chain on the sim office: RoSi scan, rendered camera, texture, features.

// The camera 10 cm above the scanner, looking along its optical axis.
Eigen::Isometry3d camera_mount() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.0, 0.0, 0.10);
  return T;
}

struct OfficeView {
  FeatureExtraction result;
  TextureStats texture;
  range::RangeImage image;
};

OfficeView office_view(const sim::World& office, const Eigen::Isometry3d& T_world_sensor,
                       sim::Lighting lighting, std::uint64_t seed) {
  OfficeView view;
  view.image =
      sim::simulate_scan(office, range::RosiModel{}, T_world_sensor, sim::ScanNoise{}, seed);
  const camera::PinholeCamera pinhole;
  sim::RenderOptions options;
  options.lighting = lighting;
  const cv::Mat bgr =
      sim::render_image(office, pinhole, T_world_sensor * camera_mount(), options, seed + 1);
  view.texture = texture_range_image(view.image, bgr, pinhole, camera_mount().inverse());
  view.result = FeatureExtractor(shipped_models()).extract(view.image, T_world_sensor);
  return view;
}

const sim::World& office() {
  static const sim::World world =
      sim::load_world(std::string(COMAP_SOURCE_ROOT) + "/sim/worlds/office.yaml");
  return world;
}

const sim::Door& office_door(const std::string& name) {
  for (const sim::Door& d : office().spec().doors)
    if (d.name == name) return d;
  throw std::runtime_error("no door " + name);
}

// The middle of the leaf face a sensor at `from` sees: the front face, or from behind the
// door (e.g. from inside the room it opens to) the back face.
Eigen::Vector3d seen_face_centre(const sim::Door& d, const Eigen::Vector3d& from) {
  const Eigen::Vector3d front = d.face_centre(0.0);
  const Eigen::Vector3d n(d.normal.x(), d.normal.y(), 0.0);
  if ((from - front).dot(n) >= 0.0) return front;
  return front - n * (d.wall_thickness + 2 * sim::Door::kLeafProud);
}

// Every door feature is a real door, measured within 5 cm; `expected` is among them.
void expect_office_doors(const OfficeView& view, const Eigen::Vector3d& sensor,
                         const std::string& expected, const char* what) {
  bool found = false;
  for (const scan::Feature& f : view.result.features) {
    if (f.feature_class != "door") continue;
    const sim::Door* match = nullptr;
    for (const sim::Door& d : office().spec().doors)
      if ((seen_face_centre(d, sensor) - f.centre).norm() < 0.3) match = &d;
    ASSERT_NE(match, nullptr) << what << ": a door feature where there is none, at "
                              << f.centre.transpose();
    const double dw = f.size.x() - match->width, dh = f.size.y() - match->height;
    const double dc = (f.centre - seen_face_centre(*match, sensor)).norm();
    std::printf("[ measured ] %s: %s size error %+.3f, %+.3f m, centre error %.3f m\n", what,
                match->name.c_str(), dw, dh, dc);
    EXPECT_LE(std::abs(dw), 0.05) << what << " " << match->name;
    EXPECT_LE(std::abs(dh), 0.05) << what << " " << match->name;
    EXPECT_LE(dc, 0.05) << what << " " << match->name;
    found = found || match->name == expected;
  }
  if (!found && !expected.empty()) {
    const RegionReport* near =
        region_near(view.result, seen_face_centre(office_door(expected), sensor));
    ADD_FAILURE() << what << ": " << expected
                  << " not found: " << (near ? near->detail : std::string("no region near it"));
  }
}

class OfficeChain : public ::testing::TestWithParam<sim::Lighting> {};

TEST_P(OfficeChain, GreenDoorFromInsideRoomC) {
  // 2.9 m in front of door-c, whose dark frame sits in a plaster wall.
  const Eigen::Vector3d face = office_door("door-c").face_centre(0.0);
  const Eigen::Vector3d sensor(4.0, 8.95, 0.6);
  const OfficeView view = office_view(office(), looking_at(sensor, face), GetParam(), 21);
  EXPECT_GT(view.texture.seen, 15000);
  expect_office_doors(view, sensor, "door-c", sim::to_string(GetParam()));
  // The dark frame around the leaf is door-sized and matches the grey door's neutral colour,
  // but it is a ring: rejected as hollow. (At night the dark frame breaks into pieces, and
  // a ring of it whose pixels blend with the plaster and the leaf may already fail the
  // colour test: rejected either way.)
  const sim::Door& door = office_door("door-c");
  const RegionReport* frame = nullptr;
  for (const RegionReport& r : view.result.rejected)
    if ((r.centre_world - seen_face_centre(door, sensor)).norm() < 0.1 &&
        std::abs(r.width - (door.width + 2 * sim::Door::kFrameWidth)) < 0.05)
      frame = &r;
  if (GetParam() == sim::Lighting::day) {
    ASSERT_NE(frame, nullptr);
  }
  if (frame) {
    if (GetParam() == sim::Lighting::day) {
      EXPECT_EQ(frame->rejection, RegionRejection::hollow) << frame->detail;
    } else {
      EXPECT_TRUE(frame->rejection == RegionRejection::hollow ||
                  frame->rejection == RegionRejection::no_colour_match)
          << frame->detail;
    }
    EXPECT_LT(frame->fill, 0.4);
  }
}

TEST_P(OfficeChain, BlueDoorAlongTheCorridor) {
  // door-b seen from the corridor's far side, 3.5 m away at about 59 deg.
  const Eigen::Vector3d face = office_door("door-b").face_centre(0.0);
  const Eigen::Vector3d sensor(12.0, 5.8, 0.6);
  const OfficeView view = office_view(office(), looking_at(sensor, face), GetParam(), 22);
  expect_office_doors(view, sensor, "door-b", sim::to_string(GetParam()));
}

TEST_P(OfficeChain, NoDoorInTheLockerAndPoster) {
  // The green door-sized locker (3.2 m away, 62 deg) and the red poster beside it.
  const Eigen::Vector3d sensor(6.0, 4.1, 0.6);
  const OfficeView view =
      office_view(office(), looking_at(sensor, {8.8, 5.55, 1.0}), GetParam(), 23);
  const RegionReport* locker = region_near(view.result, {8.8, 5.55, 1.0});
  ASSERT_NE(locker, nullptr);
  std::printf("[ measured ] %s locker: %s (%s)\n", sim::to_string(GetParam()),
              to_string(locker->rejection), locker->detail.c_str());
  for (const scan::Feature& f : view.result.features)
    EXPECT_NE(f.feature_class, "door") << "at " << f.centre.transpose();
  expect_office_doors(view, sensor, "", sim::to_string(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Lighting, OfficeChain,
                         ::testing::Values(sim::Lighting::day, sim::Lighting::night),
                         [](const auto& info) { return std::string(sim::to_string(info.param)); });

TEST(FeatureExtraction, WithoutColourThereAreNoFeatures) {
  const Eigen::Vector3d face(0.01, 4.0, 1.025);
  Scene s = scan_of(hall_yaml(), looking_at({5.01, 4.0, 0.6}, face));
  s.image.colours_rgb.clear();
  s.image.colour_seen.clear();
  const FeatureExtraction result =
      FeatureExtractor(shipped_models()).extract(s.image, s.T_world_sensor);
  EXPECT_TRUE(result.features.empty());
  EXPECT_TRUE(result.rejected.empty());
  EXPECT_EQ(result.region_of_pixel.size(), s.image.size());
}

TEST(FeatureExtraction, TextureOnlyTheAcceptedRegions) {
  const Eigen::Vector3d face(0.01, 4.0, 1.025);
  Scene s = scan_of(hall_yaml(), looking_at({4.01, 4.0, 0.6}, face));
  const FeatureExtraction result =
      FeatureExtractor(shipped_models()).extract(s.image, s.T_world_sensor);
  ASSERT_EQ(result.accepted.size(), 1u);
  const int label = result.accepted[0].label;
  keep_feature_texture(result, s.image);
  int kept = 0;
  for (std::size_t i = 0; i < s.image.size(); ++i) {
    const bool in_door = result.region_of_pixel[i] == label;
    EXPECT_EQ(s.image.colour_seen[i], in_door ? 1 : 0);
    kept += in_door;
  }
  EXPECT_EQ(kept, result.accepted[0].pixels);
}

TEST(FeatureExtraction, RejectsBadInput) {
  EXPECT_THROW(FeatureExtractor({}), std::invalid_argument);
  range::RangeImage bad = range::RosiModel{}.empty_image();
  bad.ranges.pop_back();
  EXPECT_THROW(FeatureExtractor(shipped_models()).extract(bad, Eigen::Isometry3d::Identity()),
               std::invalid_argument);
}

}  // namespace feature_extraction_test
}  // namespace comap::slave
