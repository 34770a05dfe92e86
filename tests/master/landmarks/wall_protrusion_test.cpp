#include "landmarks/wall_protrusion.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace wall_protrusion_test {

// A wall at disparity 21 (3 m) around a box face at `face_disparity`.
struct Scene {
  cv::Mat disparity = cv::Mat(480, 640, CV_32F, cv::Scalar(21.0f));
  cv::Rect box{240, 91, 157, 359};
  bool protrudes(double face_disparity) const {
    return protrudes_from_wall(disparity, box, DisparityPlane{0, 0, face_disparity},
                               camera::StereoCamera{}, 0.2);
  }
};

TEST(WallProtrusion, AFaceInTheWallDoesNotProtrude) { EXPECT_FALSE(Scene().protrudes(21.0)); }

TEST(WallProtrusion, ABoxStandingOutOfTheWallProtrudes) {
  EXPECT_TRUE(Scene().protrudes(24.0));   // 2.63 m: 0.37 m in front of the wall
  EXPECT_FALSE(Scene().protrudes(22.0));  // 2.86 m: within the 0.2 m
}

TEST(WallProtrusion, OnlyBothSidesSeenTell) {
  Scene s;
  s.disparity(cv::Rect(0, 0, 240, 480)).setTo(-1.0f);  // nothing valid left of the box
  EXPECT_FALSE(s.protrudes(24.0));
}

}  // namespace wall_protrusion_test
}  // namespace comap::master::landmarks
