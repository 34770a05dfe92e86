#include "landmarks/classifier.h"

#include <gtest/gtest.h>

#include "measured_objects.h"

namespace comap::master::landmarks {
namespace classifier_test {

// A candidate as the extractor would measure it: an upright face `w` x `h` metres standing
// at `bottom`, 3 m ahead, seen whole in both images.
Candidate candidate(double w, double h, double bottom, cv::Vec3f hsv, float fill = 0.95f) {
  Candidate c;
  c.box = cv::Rect(200, 100, static_cast<int>(w * 175), static_cast<int>(h * 175));  // 525 / 3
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
    m->corners_camera = {Eigen::Vector3d(-w / 2, -h / 2, 3), Eigen::Vector3d(w / 2, -h / 2, 3),
                         Eigen::Vector3d(w / 2, h / 2, 3), Eigen::Vector3d(-w / 2, h / 2, 3)};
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

TEST(Classifier, ALandmarkSeenWholeHasTheClasssWholeExtent) {
  const LandmarkKnowledge k = testing::measured_knowledge();
  const cv::Vec3f blue(223.0f, 210.0f, 160.0f), red(0.0f, 225.0f, 170.0f);
  // A low cabinet of a door's colour on the floor, seen top to bottom: no door.
  const double low = k.find("door")->size_min.y() * 0.85;
  const auto cabinet = classify(candidate(0.9, low, 0.0, blue), k);
  EXPECT_NE(cabinet.reason.find("door: too small"), std::string::npos) << cabinet.reason;
  // The same height with its top cut by the image border: a door seen in part.
  Candidate cut = candidate(0.9, low, 0.0, blue);
  cut.clipped_top = true;
  EXPECT_EQ(classify(cut, k).landmark_class, "door") << classify(cut, k).reason;
  // A red sign as wide as an extinguisher but hardly taller, seen whole: too squat.
  const ClassModel& ext = *k.find("fire_extinguisher");
  const double h = 0.8 * ext.size_min.y(), w = ext.size_max.x();
  const auto sign = classify(candidate(w, h, 1.2, red, 0.9f), k);
  EXPECT_NE(sign.reason.find("fire_extinguisher: squat"), std::string::npos) << sign.reason;
  // The same cut by the border on one side may be an extinguisher seen in part.
  Candidate side_cut = candidate(w, h, 1.0, red, 0.9f);
  side_cut.clipped_left = true;
  EXPECT_EQ(classify(side_cut, k).reason.find("squat"), std::string::npos)
      << classify(side_cut, k).reason;
}

TEST(Classifier, APlaneReachingBehindTheCameraIsNoMeasurement) {
  const LandmarkKnowledge k = testing::measured_knowledge();
  const cv::Vec3f blue(223.0f, 210.0f, 160.0f);
  Candidate c = candidate(0.9, 2.05, 0.0, blue);
  c.planar.corners_camera[0].z() = -4.0;
  EXPECT_NE(classify(c, k).reason.find("door: behind the camera"), std::string::npos)
      << classify(c, k).reason;
}

}  // namespace classifier_test
}  // namespace comap::master::landmarks
