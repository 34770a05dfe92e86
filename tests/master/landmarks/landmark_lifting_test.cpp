#include "landmarks/landmark_lifting.h"

#include <gtest/gtest.h>

#include "level_camera.h"

namespace comap::master::landmarks {
namespace landmark_lifting_test {

// The camera level 1.2 m above the floor looking along world +x.
Eigen::Isometry3d camera_pose() { return level_camera_pose(); }

// A 0.9 x 2.05 m door standing on the floor 3 m ahead: camera-frame corners.
Corners3d door(double bottom = 0.0, double height = 2.05) {
  const double y_bottom = 1.2 - bottom, y_top = y_bottom - height;
  return {Eigen::Vector3d(-0.45, y_top, 3.0), Eigen::Vector3d(0.45, y_top, 3.0),
          Eigen::Vector3d(0.45, y_bottom, 3.0), Eigen::Vector3d(-0.45, y_bottom, 3.0)};
}

ClassModel door_model() {
  ClassModel m;
  m.bottom_min = -0.08;
  m.bottom_max = 0.08;
  m.size_mean = {0.9, 2.05};
  return m;
}

TEST(LandmarkLifting, CornersOnAPlaneGetItsDepth) {
  const camera::StereoCamera cam;
  const Corners3d k =
      corners_on_plane(cam, {{{100, 50}, {200, 50}, {200, 300}, {100, 300}}}, {0.0, 0.0, 21.0});
  for (const auto& p : k) EXPECT_NEAR(p.z(), 3.0, 1e-12);
  EXPECT_NEAR(k[1].x() - k[0].x(), 100.0 * 3.0 / cam.fx, 1e-12);
}

TEST(LandmarkLifting, AnUnseenBottomIsCompletedToTheFloor) {
  Corners3d k = door(0.6, 1.45);  // the lower 0.6 m hidden
  std::array<bool, 4> extrapolated{};
  complete_from_model(camera_pose(), door_model(), true, false, k, extrapolated);
  EXPECT_EQ(extrapolated, (std::array<bool, 4>{false, false, true, true}));
  for (int i = 0; i < 4; ++i) EXPECT_LT((k[i] - door()[i]).norm(), 1e-9) << i;
}

TEST(LandmarkLifting, AnUnseenTopTakesTheModelsHeight) {
  Corners3d k = door(0.0, 1.5);  // cut at the top
  std::array<bool, 4> extrapolated{};
  complete_from_model(camera_pose(), door_model(), false, true, k, extrapolated);
  EXPECT_EQ(extrapolated, (std::array<bool, 4>{true, true, false, false}));
  for (int i = 0; i < 4; ++i) EXPECT_LT((k[i] - door()[i]).norm(), 1e-9) << i;
  // Seen edges stay where they are.
  Corners3d seen = door(0.0, 1.5);
  std::array<bool, 4> none{};
  complete_from_model(camera_pose(), door_model(), false, false, seen, none);
  EXPECT_EQ(none, (std::array<bool, 4>{}));
  EXPECT_EQ(seen[0], door(0.0, 1.5)[0]);
}

TEST(LandmarkLifting, ThePlacedLandmarkFacesTheCamera) {
  const Corners3d k = door();
  DetectedLandmark lm;
  // The corners' normal points away from the camera here: it is turned round.
  place_landmark(k, corners_normal(k, Eigen::Vector3d::UnitX()), camera_pose(), lm);
  EXPECT_NEAR(lm.size.x(), 0.9, 1e-12);
  EXPECT_NEAR(lm.size.y(), 2.05, 1e-12);
  EXPECT_NEAR(lm.centre_world.x(), 3.0, 1e-12);
  EXPECT_NEAR(lm.centre_world.z(), 1.025, 1e-12);
  EXPECT_NEAR(lm.normal_world.x(), -1.0, 1e-12);
  EXPECT_NEAR(lm.distance, (0.25 * (k[0] + k[1] + k[2] + k[3])).norm(), 1e-12);
  EXPECT_NEAR(lm.corners_world[3].z(), 0.0, 1e-12);
  const Corners3d flat = {k[0], k[0], k[0], k[0]};
  EXPECT_EQ(corners_normal(flat, Eigen::Vector3d::UnitY()), Eigen::Vector3d::UnitY());
}

}  // namespace landmark_lifting_test
}  // namespace comap::master::landmarks
