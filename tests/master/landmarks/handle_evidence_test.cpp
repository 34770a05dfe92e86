// The handle's evidence on drawn doors 3 m ahead of the camera (175 px per metre): a blue
// 0.9 x 2.05 m leaf with its steel lever 1.05 m up, 0.12 m in from its right edge.
#include "landmarks/handle_evidence.h"

#include <gtest/gtest.h>

#include "measured_objects.h"
#include "synthetic_scene.h"

namespace comap::master::landmarks {
namespace handle_evidence_test {

constexpr double kDisparity = 21.0;  // 525 * 0.12 / 3

struct Door {
  testing::DrawnScene scene;
  Door() {
    scene.floor_row = 450;
    testing::DrawnDoor d;
    d.leaf = cv::Rect(240, 91, 157, 359);
    d.frame_px = 10;
    d.handle = cv::Rect(365, 264, 21, 4);
    d.highlight = false;
    scene.doors = {d};
  }
  HandleEvidence evidence(std::array<bool, 2> side_unseen = {false, false}) const {
    const camera::StereoCamera cam;
    const auto leaf = testing::leaf_corners(scene.doors[0].leaf);
    std::array<cv::Point2f, 4> quad;
    std::array<Eigen::Vector3d, 4> corners;
    for (int i = 0; i < 4; ++i) {
      quad[i] = leaf[i];
      corners[i] = cam.point(leaf[i].x, leaf[i].y, kDisparity);
    }
    const ClassModel* door = testing::measured_knowledge().find("door");
    return handle_evidence(testing::draw_scene(scene, 0, 3), quad, corners, cam, *door, 1.0,
                           side_unseen);
  }
};

TEST(HandleEvidence, TheLeverIsSeenWhereTheModelPutsIt) {
  EXPECT_EQ(Door().evidence(), HandleEvidence::seen);
}

TEST(HandleEvidence, ABareFaceLookedAtBesideBothEdgesHasNoHandle) {
  Door bare;
  bare.scene.doors[0].handle = cv::Rect(0, 0, 1, 1);  // no lever on the face
  EXPECT_EQ(bare.evidence(), HandleEvidence::absent);
  // The lever's edge unseen: only the other place was looked at.
  EXPECT_EQ(bare.evidence({false, true}), HandleEvidence::unknown);
  EXPECT_EQ(bare.evidence({true, true}), HandleEvidence::unknown);
}

TEST(HandleEvidence, ALeverFarFromWhereTheModelPutsItDoesNotCount) {
  Door low;
  low.scene.doors[0].handle = cv::Rect(365, 380, 21, 4);  // 0.4 m lower
  EXPECT_EQ(low.evidence(), HandleEvidence::absent);
}

TEST(HandleEvidence, RejectionsNameWhatIsMissing) {
  const std::array<bool, 4> whole{};
  EXPECT_EQ(handle_rejection(HandleEvidence::seen, whole), nullptr);
  EXPECT_STREQ(handle_rejection(HandleEvidence::absent, whole), "no handle");
  EXPECT_EQ(handle_rejection(HandleEvidence::unknown, whole), nullptr);
  // Unknown, the bottom hidden and one vertical edge cut: too little of the face is left.
  EXPECT_STREQ(handle_rejection(HandleEvidence::unknown, {true, false, false, true}),
               "too little seen");
  EXPECT_EQ(handle_rejection(HandleEvidence::unknown, {true, false, false, false}), nullptr);
}

}  // namespace handle_evidence_test
}  // namespace comap::master::landmarks
