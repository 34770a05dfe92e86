#include "landmarks/classifier.h"

#include <gtest/gtest.h>

#include "measured_objects.h"

namespace comap::master::landmarks {
namespace classifier_test {

// A candidate as the extractor would measure it: an upright face `w` x `h` metres standing
// at `bottom`, 3 m ahead, seen whole in both images.
Candidate candidate(double w, double h, double bottom, cv::Vec3f hsv, float fill = 0.95f) {
  Candidate c;
  c.mean_hsv = hsv;
  c.fill = fill;
  c.stereo.ok = true;
  c.stereo.match_score = 0.95;
  c.stereo.right_inside = 1.0;
  c.stereo.rms = 0.1;
  c.stereo.sides = 2;
  for (Measurement* m : {&c.planar, &c.upright}) {
    m->size = {w, h};
    m->bottom_height = bottom;
    m->top_height = bottom + h;
    m->centre_camera = {0, 0, 3};
    m->normal_camera = {0, 0, -1};
    m->view_angle = 0.0;
    m->normal_world_z = 0.0;
  }
  return c;
}

TEST(Classifier, AcceptsADoorAndAnExtinguisherRejectsAWideRectangleAndABin) {
  const LandmarkKnowledge k = testing::measured_knowledge();
  const cv::Vec3f blue(223.0f, 210.0f, 160.0f), red(0.0f, 225.0f, 170.0f);
  EXPECT_EQ(classify(candidate(0.9, 2.05, 0.0, blue), k).landmark_class, "door");
  EXPECT_EQ(classify(candidate(0.16, 0.55, 0.3, red, 0.85f), k).landmark_class,
            "fire_extinguisher");
  // A wide rectangle of a door's colour: too wide for a door.
  const auto wide = classify(candidate(2.0, 2.05, 0.0, blue), k);
  EXPECT_TRUE(wide.landmark_class.empty());
  EXPECT_NE(wide.reason.find("door: too large"), std::string::npos) << wide.reason;
  // A red bin: short and wide, on the floor: neither a door nor an extinguisher.
  const auto bin = classify(candidate(0.34, 0.45, 0.0, red, 0.85f), k);
  EXPECT_TRUE(bin.landmark_class.empty()) << bin.landmark_class;
  EXPECT_NE(bin.reason.find("fire_extinguisher: too large"), std::string::npos) << bin.reason;
  // A poster of a door's colour hung at eye height: too small (seen whole, unclipped).
  EXPECT_TRUE(classify(candidate(0.6, 0.85, 1.0, blue), k).landmark_class.empty());
  // A door lying flat (a table top of a door's colour) is not upright.
  Candidate flat = candidate(0.9, 2.05, 0.0, blue);
  flat.planar.normal_world_z = 0.9;
  EXPECT_NE(classify(flat, k).reason.find("not upright"), std::string::npos);
  // Less than three quarters seen: the door cut by the image's left edge to 60 %.
  Candidate cut = candidate(0.5, 2.05, 0.0, blue);
  cut.clipped_left = true;
  EXPECT_NE(classify(cut, k).reason.find("door: visibility"), std::string::npos);
  // A door whose bottom is hidden still counts when its top stands at a door's height.
  Candidate hidden = candidate(0.9, 1.6, 0.45, blue);
  hidden.occluded_bottom = true;
  EXPECT_EQ(classify(hidden, k).landmark_class, "door");
}

TEST(Classifier, BottomHeightToleratesThePoseUncertaintyItIsGiven) {
  const LandmarkKnowledge k = testing::measured_knowledge();
  const cv::Vec3f blue(223.0f, 210.0f, 160.0f);
  // A door measured 0.25 m above the floor, 3 m away: a pose 0.1 m too low and pitched.
  const Candidate lifted = candidate(0.9, 2.05, 0.25, blue);
  EXPECT_NE(classify(lifted, k).reason.find("door: bottom height"), std::string::npos);
  ClassifierOptions o;
  o.pose_height_error = 0.1;
  EXPECT_TRUE(classify(lifted, k, o).landmark_class.empty());  // 0.1 m slack is not enough
  o.pose_pitch_error_deg = 2.0;                                // + 3 m * tan(2 deg) = 0.105 m
  EXPECT_EQ(classify(lifted, k, o).landmark_class, "door");
}

}  // namespace classifier_test
}  // namespace comap::master::landmarks
