#include "landmarks/detected_landmark.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace detected_landmark_test {

TEST(DetectedLandmark, ObservationWeighsByDistanceAndTakesTheLessSeenImage) {
  DetectedLandmark lm;
  lm.landmark_class = "door";
  lm.centre_world = {3, 1, 1};
  lm.size = {0.9, 2.05};
  lm.visibility_left = 1.0;
  lm.visibility_right = 0.8;
  lm.distance = 4.0;
  const LandmarkObservation o = lm.observation(42);
  EXPECT_EQ(o.landmark_class, "door");
  EXPECT_EQ(o.centre, lm.centre_world);
  EXPECT_DOUBLE_EQ(o.visibility, 0.8);
  EXPECT_DOUBLE_EQ(o.weight, 1.0 / 16.0);
  EXPECT_EQ(o.stamp_ns, 42);
  lm.distance = 0.5;  // nearer than a metre weighs as a metre
  EXPECT_DOUBLE_EQ(lm.observation().weight, 1.0);
}

}  // namespace detected_landmark_test
}  // namespace comap::master::landmarks
