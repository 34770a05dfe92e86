// The per-region measurement on the drawn office door (3 m ahead, 175 px per metre).
#include "landmarks/candidate_measurement.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "synthetic_scene.h"

namespace comap::master::landmarks {
namespace candidate_measurement_test {

constexpr int kDisparity = 21;

struct Frame {
  testing::DrawnScene scene;
  cv::Mat left, right, right_grey, disparity;
  Preprocessed pre;
  Segmentation seg;
  camera::StereoCamera camera;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Frame() {
    scene.floor_row = 450;
    testing::DrawnDoor d;
    d.leaf = cv::Rect(240, 91, 157, 359);
    d.frame_px = 10;
    d.handle = cv::Rect(365, 264, 21, 4);
    scene.doors = {d};
    left = testing::draw_scene(scene, 0, 3);
    right = testing::draw_scene(scene, kDisparity, 1003);
    cv::cvtColor(right, right_grey, cv::COLOR_BGR2GRAY);
    pre = preprocess(left);
    seg = grow_regions(pre);
    disparity = cv::Mat(left.size(), CV_32F, cv::Scalar(static_cast<float>(kDisparity)));
  }
  // The region of the leaf: the best intersection over union with it.
  const Region& door() const {
    const cv::Rect& leaf = scene.doors[0].leaf;
    const Region* best = nullptr;
    double best_iou = 0.0;
    for (const Region& r : seg.regions) {
      const double inter = (r.box & leaf).area();
      const double iou = inter / (r.box.area() + leaf.area() - inter);
      if (iou > best_iou) {
        best_iou = iou;
        best = &r;
      }
    }
    return *best;
  }
  Candidate measured() const {
    const FrameView view{pre, right_grey, disparity, camera, T};
    return measure_candidate(door(), seg, view, RegionStereoOptions{}, LandmarkExtractorOptions{});
  }
};

TEST(CandidateMeasurement, TheDrawnDoorIsMeasuredOnItsPlane) {
  const Frame f;
  const Candidate c = f.measured();
  ASSERT_TRUE(c.stereo.ok);
  EXPECT_NEAR(c.stereo.plane.at(318.0, 270.0), kDisparity, 0.3);
  const auto leaf = testing::leaf_corners(f.scene.doors[0].leaf);
  for (int i = 0; i < 4; ++i) EXPECT_LT(cv::norm(c.quad_px[i] - leaf[i]), 2.0) << i;
  EXPECT_NEAR(c.planar.size.x(), 0.9, 0.03);
  EXPECT_NEAR(c.planar.size.y(), 2.05, 0.03);
  EXPECT_FALSE(c.clipped_left || c.clipped_right || c.clipped_top || c.clipped_bottom);
  EXPECT_FALSE(c.occluded_left || c.occluded_right || c.occluded_top || c.occluded_bottom);
}

TEST(CandidateMeasurement, ANearerSurfaceBesideTheDoorMarksThatSideOccluded) {
  Frame f;
  f.disparity(cv::Rect(0, 0, 236, 480)).setTo(30.0f);  // 2.1 m away, left of the door
  const Candidate c = f.measured();
  ASSERT_TRUE(c.stereo.ok);
  EXPECT_TRUE(c.occluded_left);
  EXPECT_FALSE(c.occluded_right);
}

TEST(CandidateMeasurement, WithoutStereoNothingMoreIsMeasured) {
  Frame f;
  f.right_grey.setTo(128);  // a blank right image: no match
  const Candidate c = f.measured();
  EXPECT_FALSE(c.stereo.ok);
  EXPECT_EQ(c.planar.size, Eigen::Vector2d::Zero());
  EXPECT_EQ(c.quad_px[2], cv::Point2f(0, 0));
}

TEST(CandidateMeasurement, ClippedSidesAreThoseWithinTheEdgeOfTheBorder) {
  Candidate c;
  mark_clipped_sides(cv::Rect(3, 100, 200, 378), cv::Size(640, 480), 4, c);
  EXPECT_TRUE(c.clipped_left);
  EXPECT_FALSE(c.clipped_top);
  EXPECT_FALSE(c.clipped_right);
  EXPECT_TRUE(c.clipped_bottom);  // ends at row 478 > 480 - 4
  EXPECT_TRUE(c.bottom_unseen());
  EXPECT_FALSE(c.top_unseen());
}

TEST(CandidateMeasurement, DarkFramesLowerTheEdgeGradientToAPoint) {
  RegionStereoOptions o;
  o.min_edge_gradient = 40.0;
  EXPECT_DOUBLE_EQ(region_stereo_options(o, 1.0).min_edge_gradient, 40.0);
  EXPECT_DOUBLE_EQ(region_stereo_options(o, 2.0).min_edge_gradient, 20.0);
  EXPECT_DOUBLE_EQ(region_stereo_options(o, 3.0).min_edge_gradient, 16.0);
}

}  // namespace candidate_measurement_test
}  // namespace comap::master::landmarks
