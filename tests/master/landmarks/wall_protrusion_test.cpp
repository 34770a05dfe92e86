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

TEST(WallProtrusion, OneSideSeenTellsWhenTheOtherShowsNoWall) {
  Scene s;
  s.disparity(cv::Rect(0, 0, 240, 480)).setTo(-1.0f);  // nothing valid left of the box
  EXPECT_TRUE(s.protrudes(24.0));
  EXPECT_FALSE(s.protrudes(21.0));
  s.disparity.setTo(-1.0f);  // no wall seen at all: nothing said
  EXPECT_FALSE(s.protrudes(24.0));
}

TEST(WallProtrusion, ASideWithTheWallAtTheFaceSaysItIsSet) {
  Scene s;
  s.disparity(cv::Rect(0, 0, 240, 480)).setTo(24.0f);  // the wall left of the box at the face
  EXPECT_FALSE(s.protrudes(24.0));
}

// fx * baseline = 63 px m: a wall at `wall_m` around an extinguisher-sized box whose face is
// `standoff_m` in front of it.
bool flush(double wall_m, double standoff_m) {
  const camera::StereoCamera cam;
  const double fb = cam.fx * cam.baseline;
  const cv::Mat disparity(480, 640, CV_32F, cv::Scalar(fb / wall_m));
  return flush_with_wall(disparity, cv::Rect(310, 200, 20, 80),
                         DisparityPlane{0, 0, fb / (wall_m - standoff_m)}, cam, 0.05, 0.4);
}

TEST(WallProtrusion, AFaceOnTheWallNearbyIsFlush) {
  EXPECT_TRUE(flush(2.0, 0.0));    // a sign
  EXPECT_TRUE(flush(2.0, 0.03));   // within 5 cm
  EXPECT_FALSE(flush(2.0, 0.12));  // a mounted extinguisher
}

TEST(WallProtrusion, FlushIsNotSaidBeyondWhatTheDisparityResolves) {
  // At 5 m a 5 cm standoff is 0.13 px of disparity: a face on the wall is not called flush.
  EXPECT_FALSE(flush(5.0, 0.0));
  // At 2.5 m it is 0.5 px: said.
  EXPECT_TRUE(flush(2.5, 0.0));
}

}  // namespace wall_protrusion_test
}  // namespace comap::master::landmarks
