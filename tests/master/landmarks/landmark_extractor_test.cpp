#include "landmarks/landmark_extractor.h"

#include <gtest/gtest.h>

#include "landmark_evaluation.h"
#include "landmarks/landmark_corners.h"
#include "landmarks/landmark_map.h"
#include "level_camera.h"
#include "measured_objects.h"
#include "random.h"
#include "simulated_stereo_camera.h"
#include "synthetic_scene.h"
#include "world_reader.h"

namespace comap::master::landmarks {
namespace landmark_extractor_test {

using testing::DrawnDoor;
using testing::DrawnScene;

// Everything drawn lies 3 m ahead of a level camera 1.2 m above the floor, looking along
// world +x: disparity 525 * 0.12 / 3 = 21 px, 175 px per metre.
constexpr double kDepth = 3.0;
constexpr int kDisparity = 21;
constexpr double kPxPerM = 525.0 / kDepth;

Eigen::Isometry3d camera_pose() { return level_camera_pose(); }

// World point of left-image pixel (u, v) on the plane 3 m ahead.
Eigen::Vector3d world_of(double u, double v) {
  const camera::StereoCamera cam;
  return camera_pose() * cam.point(u, v, kDisparity);
}

// A blue 0.9 x 2.05 m door (frame, handle at 1.05 m, a soft highlight) standing on the
// floor, a red extinguisher (0.16 x 0.55 m, 0.3 m up) and a red bin (0.34 x 0.45 m).
DrawnScene office_scene() {
  DrawnScene s;
  s.floor_row = 450;  // the floor's edge 1.2 m below the eye: 239.5 + 1.2 * 175
  DrawnDoor d;
  d.leaf = cv::Rect(240, 91, 157, 359);  // 0.9 x 2.05 m, bottom at row 449
  d.frame_px = 10;                       // 6 cm
  d.handle = cv::Rect(365, 264, 21, 4);  // 0.12 x 0.024 m at 1.05 m, 0.12 m from the edge
  s.doors = {d};
  s.red_boxes = {cv::Rect(100, 301, 28, 96),   // extinguisher: rows 301..396 (0.85..0.3 m)
                 cv::Rect(480, 371, 60, 79)};  // bin on the floor
  return s;
}

camera::StereoFrame input_of(const DrawnScene& s, std::uint64_t seed) {
  camera::StereoFrame in;
  in.left = testing::draw_scene(s, 0, seed);
  in.right = testing::draw_scene(s, kDisparity, seed + 1000);
  in.T_world_left = camera_pose();
  return in;
}

// Why each candidate was refused, for failure messages.
std::string rejections(const LandmarkExtraction& r) {
  std::string text = "floor fit " + std::string(r.floor.ok ? "ok" : "none") + "; refused:";
  for (const auto& c : r.rejected)
    text += " [" + std::to_string(c.box.x) + "," + std::to_string(c.box.y) + " " +
            std::to_string(c.box.width) + "x" + std::to_string(c.box.height) + ": " + c.reason +
            "]";
  return text;
}

const DetectedLandmark* find(const LandmarkExtraction& r, const std::string& cls) {
  for (const auto& l : r.landmarks)
    if (l.landmark_class == cls) return &l;
  return nullptr;
}

TEST(LandmarkExtractor, FindsTheDrawnDoorAndExtinguisherIn3DAndRejectsTheBin) {
  const LandmarkExtractor ex(testing::measured_knowledge());
  const DrawnScene scene = office_scene();
  const LandmarkExtraction r = ex.extract(input_of(scene, 3));
  ASSERT_EQ(r.landmarks.size(), 2u) << rejections(r);
  const DetectedLandmark* door = find(r, "door");
  const DetectedLandmark* ext = find(r, "fire_extinguisher");
  ASSERT_TRUE(door && ext);

  // Door: its leaf's centre and size, corners on the drawn leaf's corners.
  const auto leaf = testing::leaf_corners(scene.doors[0].leaf);
  const Eigen::Vector3d centre =
      0.25 * (world_of(leaf[0].x, leaf[0].y) + world_of(leaf[1].x, leaf[1].y) +
              world_of(leaf[2].x, leaf[2].y) + world_of(leaf[3].x, leaf[3].y));
  EXPECT_LT((door->centre_world - centre).norm(), 0.03) << door->centre_world.transpose();
  EXPECT_NEAR(door->centre_world.z(), 1.025, 0.03);
  EXPECT_NEAR(door->size.x(), 157 / kPxPerM, 0.03);
  EXPECT_NEAR(door->size.y(), 359 / kPxPerM, 0.03);
  EXPECT_NEAR(door->distance, kDepth, 0.05);
  EXPECT_LT(door->normal_world.x(), -0.99);  // facing the camera: world -x
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(door->corner_detected[i]) << i;
    EXPECT_LT(cv::norm(door->corners_px[i] - leaf[i]), 1.5) << i << " " << door->corners_px[i];
    EXPECT_LT((door->corners_world[i] - world_of(leaf[i].x, leaf[i].y)).norm(), 0.03) << i;
  }
  EXPECT_GE(door->visibility_left, 0.95);
  EXPECT_GE(door->visibility_right, 0.95);
  const auto colour = door->colour_rgb;
  EXPECT_LT(colour[0], 80);
  EXPECT_GT(colour[2], 140);  // blue

  // Extinguisher: 0.16 x 0.55 m, centre 0.575 m above the floor.
  EXPECT_NEAR(ext->size.x(), 28 / kPxPerM, 0.03);
  EXPECT_NEAR(ext->size.y(), 96 / kPxPerM, 0.03);
  EXPECT_NEAR(ext->centre_world.z(), 1.2 - (349.0 - 239.5) / kPxPerM, 0.03);
  EXPECT_NEAR(ext->distance, (world_of(113.5, 348.5) - camera_pose().translation()).norm(), 0.1);

  // The bin was looked at and turned down.
  bool bin_rejected = false;
  for (const auto& rej : r.rejected)
    if ((rej.box & cv::Rect(480, 371, 60, 79)).area() > 3000) bin_rejected = true;
  EXPECT_TRUE(bin_rejected);

  EXPECT_GT(r.timings.total, 0.0);
  EXPECT_GE(r.timings.total, r.timings.preprocess + r.timings.regions);
  EXPECT_GT(r.regions, 3);
}

TEST(LandmarkExtractor, RejectsAWideDoorColouredRectangleAndAHandlelessOne) {
  const LandmarkExtractor ex(testing::measured_knowledge());
  DrawnScene wide = office_scene();
  wide.red_boxes.clear();
  wide.doors[0].leaf = cv::Rect(130, 91, 350, 359);  // 2 m wide
  wide.doors[0].handle = cv::Rect(435, 264, 21, 4);
  EXPECT_EQ(find(ex.extract(input_of(wide, 5)), "door"), nullptr);

  DrawnScene locker = office_scene();
  locker.red_boxes.clear();
  locker.doors[0].handle = cv::Rect(0, 0, 1, 1);  // no lever on the face
  locker.doors[0].highlight = false;
  const LandmarkExtraction r = ex.extract(input_of(locker, 6));
  EXPECT_EQ(find(r, "door"), nullptr);
  bool no_handle = false;
  for (const auto& rej : r.rejected) no_handle |= rej.reason.find("no handle") != std::string::npos;
  EXPECT_TRUE(no_handle);
}

TEST(LandmarkExtractor, ADoorWhoseLeverSideIsCutByTheBorderIsStillADoor) {
  // The leaf runs 16 px past the right border, its lever with it: only the other edge can
  // show a lever, and one empty side does not make a handleless locker.
  const LandmarkExtractor ex(testing::measured_knowledge());
  DrawnScene cut = office_scene();
  cut.red_boxes.clear();
  cut.doors[0].leaf = cv::Rect(499, 91, 157, 359);
  cut.doors[0].handle = cv::Rect(624 + 21, 264, 21, 4);
  const LandmarkExtraction r = ex.extract(input_of(cut, 8));
  const DetectedLandmark* door = find(r, "door");
  ASSERT_NE(door, nullptr);
  EXPECT_TRUE(door->clipped[1]);
  EXPECT_NEAR(door->size.y(), 359 / kPxPerM, 0.05);
}

TEST(LandmarkExtractor, NightFrameStillGivesTheDoor) {
  const LandmarkExtractor ex(testing::measured_knowledge());
  DrawnScene night = office_scene();
  night.brightness = 0.35;
  night.noise_sigma = 4.0;
  const LandmarkExtraction r = ex.extract(input_of(night, 7));
  const DetectedLandmark* door = find(r, "door");
  ASSERT_NE(door, nullptr);
  EXPECT_NEAR(door->distance, kDepth, 0.1);
  EXPECT_NEAR(door->size.y(), 2.05, 0.05);
}

TEST(LandmarkExtractor, RepeatedViewsMergeIntoOneKnowledgeBasePatch) {
  const LandmarkExtractor ex(testing::measured_knowledge());
  LandmarkMap kb;
  const DrawnScene scene = office_scene();
  for (std::uint64_t seed = 10; seed < 15; ++seed) {
    const LandmarkExtraction r = ex.extract(input_of(scene, seed));
    for (const auto& l : r.landmarks) kb.add(l.observation(static_cast<std::int64_t>(seed)));
  }
  ASSERT_EQ(kb.patches().size(), 2u);
  const auto doors = kb.query("door");
  ASSERT_EQ(doors.size(), 1u);
  EXPECT_EQ(doors[0].observations, 5u);
  EXPECT_NEAR(doors[0].position.z(), 1.025, 0.03);
  EXPECT_EQ(kb.query("fire_extinguisher", doors[0].position, 1.0).size(), 0u);
  EXPECT_EQ(kb.query("fire_extinguisher", doors[0].position, 2.0).size(), 1u);
}

TEST(LandmarkExtractor, CornerDetectorsAgreeOnTheDrawnDoor) {
  const LandmarkExtractor ex(testing::measured_knowledge());
  const DrawnScene scene = office_scene();
  const camera::StereoFrame in = input_of(scene, 21);
  const LandmarkExtraction r = ex.extract(in);
  const DetectedLandmark* door = find(r, "door");
  ASSERT_NE(door, nullptr);
  cv::Mat grey;
  cv::cvtColor(in.left, grey, cv::COLOR_BGR2GRAY);
  const auto leaf = testing::leaf_corners(scene.doors[0].leaf);
  for (CornerMethod m : {CornerMethod::sojka, CornerMethod::shi_tomasi, CornerMethod::harris}) {
    std::array<bool, 4> found{};
    const auto c = landmark_corners(grey, *door, m, ex.options(), &found);
    int n = 0;
    for (int i = 0; i < 4; ++i) {
      if (!found[i]) continue;
      ++n;
      EXPECT_LT(cv::norm(c[i] - leaf[i]), 2.0) << to_string(m) << " " << i;
    }
    // Sojka's finds all four; the OpenCV measures may miss the T-junction where the leaf,
    // its frame and the floor meet.
    EXPECT_GE(n, m == CornerMethod::sojka ? 4 : 3) << to_string(m);
  }
}

}  // namespace landmark_extractor_test
}  // namespace comap::master::landmarks

namespace comap::master::landmarks {
namespace landmark_extractor_test {

// Frame 11 of `comap-sim eval-landmarks --frames 200 --seed 1`, by night: the exit door
// at the end of the office corridor, 6.7 m ahead. The floor in front of its bottom edge
// lies nearer than the door, and dense stereo is noisy on the dim walls beside it; neither
// may count as an occluder, or the door's outline would be unseen.
TEST(LandmarkExtractor, FloorAndDimWallsDoNotHideAFarDoorsOutline) {
  const sim::World world = sim::load_world(COMAP_SOURCE_ROOT "/sim/worlds/office.yaml");
  const LandmarkKnowledge knowledge =
      load_knowledge(COMAP_SOURCE_ROOT "/master/models/landmarks.yaml");
  const sim::StereoRig rig;
  const sim::Door* exit = nullptr;
  for (const sim::Door& d : world.spec().doors)
    if (d.name == "exit") exit = &d;
  ASSERT_NE(exit, nullptr);
  const std::uint64_t seed = sim::derive_seed(1, 0xe7a1);  // as the evaluation derives it
  const auto poses = sim::landmark_survey_poses(world, 200, seed);
  sim::RenderOptions night;
  night.lighting = sim::Lighting::night;
  const sim::RenderedStereo f =
      sim::render_stereo(world, rig, poses[11], night, sim::derive_seed(seed, 11));
  const camera::StereoFrame in = sim::stereo_frame_of(f, rig);

  const auto exit_door = [&](const LandmarkExtraction& r) -> const DetectedLandmark* {
    for (const auto& l : r.landmarks)
      if (l.landmark_class == "door" &&
          (l.centre_world - exit->face_centre(0.0)).head<2>().norm() < 0.3)
        return &l;
    return nullptr;
  };
  const LandmarkExtraction r = LandmarkExtractor(knowledge).extract(in);
  const DetectedLandmark* door = exit_door(r);
  ASSERT_NE(door, nullptr);
  EXPECT_FALSE(door->occluded[3]) << "the floor taken for an occluder";
  EXPECT_NEAR(door->size.x(), exit->width, 0.1);
  EXPECT_NEAR(door->size.y(), exit->height, 0.1);

  // Dense stereo puts the floor strip below the door 2.5 px nearer than the door (1.7 px
  // of it noise on the dark carpet). Allowing for that noise, the strip can be the floor;
  // without the allowance the bottom is taken for hidden (the test sees what it claims to).
  const auto bottom_hidden = [&](const LandmarkExtractorOptions& o) {
    const LandmarkExtraction res = LandmarkExtractor(knowledge, o).extract(in);
    if (const DetectedLandmark* d = exit_door(res)) return d->occluded[3];
    return true;  // lost (its outline unseen)
  };
  LandmarkExtractorOptions neither;
  neither.dense_disparity_noise = 0.0;
  neither.floor_tolerance = -1.0;
  EXPECT_TRUE(bottom_hidden(neither));
}

}  // namespace landmark_extractor_test
}  // namespace comap::master::landmarks
