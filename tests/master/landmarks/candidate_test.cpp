#include "landmarks/candidate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "level_camera.h"

namespace comap::master::landmarks {
namespace candidate_test {

// The camera level 1.2 m above the floor looking along world +x.
Eigen::Isometry3d camera_pose() { return level_camera_pose(); }

// A 157 x 359 px face 3 m ahead (disparity 21), standing on the floor: 0.9 x 2.05 m.
Candidate face(double slope = 0.0) {
  Candidate c;
  c.quad_px = {{{240.0f, 90.5f}, {397.0f, 90.5f}, {397.0f, 449.5f}, {240.0f, 449.5f}}};
  c.stereo.plane = {slope, 0.0, 21.0 - slope * 318.5};
  return c;
}

TEST(Candidate, AFrontoParallelFaceMeasuresTheSameUnderBothModels) {
  Candidate c = face();
  measure(camera::StereoCamera{}, camera_pose(), c);
  // (The upright plane is square to the centre's horizontal line of sight, 0.1 degree off
  // the face's own plane here.)
  for (const Measurement* m : {&c.planar, &c.upright}) {
    EXPECT_NEAR(m->size.x(), 157.0 * 3.0 / 525.0, 1e-5);
    EXPECT_NEAR(m->size.y(), 359.0 * 3.0 / 525.0, 1e-5);
    EXPECT_NEAR(m->bottom_height, 0.0, 1e-5);
    EXPECT_NEAR(m->top_height, 359.0 * 3.0 / 525.0, 1e-5);
    EXPECT_NEAR(m->normal_camera.z(), -1.0, 1e-5);
    // The line of sight to the centre (318.5, 270) is 0.058 rad off the axis.
    EXPECT_NEAR(m->view_angle, std::atan(std::hypot(1.0, 30.5) / 525.0), 1e-3);
  }
  EXPECT_EQ(c.planar.corners_camera[0].z(), c.planar.corners_camera[2].z());
}

TEST(Candidate, ASlantedFaceIsWiderOnItsPlaneThanAsASilhouette) {
  // Disparity from 17 at the left edge to 25 at the right: a face turned about 40 degrees.
  Candidate c = face(8.0 / 157.0);
  measure(camera::StereoCamera{}, camera_pose(), c);
  EXPECT_GT(c.planar.size.x(), c.upright.size.x() + 0.1);
  EXPECT_GT(c.planar.view_angle, 0.5);
  EXPECT_LT(c.upright.view_angle, 0.07);
}

}  // namespace candidate_test
}  // namespace comap::master::landmarks
