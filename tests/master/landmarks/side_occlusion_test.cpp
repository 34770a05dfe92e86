#include "landmarks/side_occlusion.h"

#include <gtest/gtest.h>

#include "level_camera.h"

namespace comap::master::landmarks {
namespace side_occlusion_test {

// A face at disparity 21 (3 m) in a wall of the same depth, the camera level 1.2 m above the
// floor looking along world +x (as in the extractor test).
Eigen::Isometry3d camera_pose() { return level_camera_pose(); }

struct Scene {
  cv::Mat disparity = cv::Mat(480, 640, CV_32F, cv::Scalar(21.0f));
  cv::Rect box{240, 91, 157, 300};
  double face_disparity = 21.0;
  std::array<bool, 4> occluded(const LandmarkExtractorOptions& o = {}) const {
    return occluded_sides(disparity, box, DisparityPlane{0, 0, face_disparity},
                          camera::StereoCamera{}, camera_pose(), o);
  }
};

TEST(SideOcclusion, AFaceInItsWallIsHiddenNowhere) {
  EXPECT_EQ(Scene().occluded(), (std::array<bool, 4>{false, false, false, false}));
}

TEST(SideOcclusion, ANearerSurfaceBesideASideHidesIt) {
  Scene s;
  s.disparity(cv::Rect(0, 0, 238, 480)).setTo(30.0f);  // a cabinet 2.1 m away, left of it
  EXPECT_EQ(s.occluded(), (std::array<bool, 4>{true, false, false, false}));
  LandmarkExtractorOptions wide_margin;
  wide_margin.occluder_margin = 1.0;  // 0.9 m nearer is not enough then
  EXPECT_FALSE(s.occluded(wide_margin)[0]);
}

TEST(SideOcclusion, TheFloorInFrontOfTheBottomEdgeHidesNothing) {
  // A door 6.3 m away (disparity 10) standing on the floor, its bottom edge at row 339.5.
  // Below it the floor, whose disparity 0.12 (v - 239.5) / 1.2 dense stereo gives 1.5 px
  // too near (dark carpet): more than its noise nearer than the door, but the floor within
  // that noise.
  Scene s;
  s.face_disparity = 10.0;
  s.box = cv::Rect(280, 169, 75, 171);
  s.disparity.setTo(10.0f);
  for (int v = 341; v < 480; ++v)
    s.disparity.row(v).setTo(static_cast<float>(0.1 * (v - 239.5) + 1.5));
  EXPECT_FALSE(s.occluded()[3]);
  LandmarkExtractorOptions no_floor;  // without the allowance it is taken for an occluder
  no_floor.dense_disparity_noise = 0.0;
  no_floor.floor_tolerance = -1.0;
  EXPECT_TRUE(s.occluded(no_floor)[3]);
  // A box on the floor in front of the door, 2.4 m nearer: that hides the bottom edge.
  s.disparity(cv::Rect(250, 341, 140, 139)).setTo(16.0f);
  EXPECT_TRUE(s.occluded()[3]);
}

}  // namespace side_occlusion_test
}  // namespace comap::master::landmarks
