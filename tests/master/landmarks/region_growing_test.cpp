#include "landmarks/region_growing.h"

#include <gtest/gtest.h>

#include "landmarks/preprocess.h"
#include "synthetic_scene.h"

namespace comap::master::landmarks {
namespace region_growing_test {

using testing::draw_scene;
using testing::DrawnScene;

// The region whose box overlaps `box` best.
const Region* best_overlap(const Segmentation& seg, const cv::Rect& box, double* iou_out) {
  const Region* best = nullptr;
  double best_iou = 0.0;
  for (const Region& r : seg.regions) {
    const double inter = (r.box & box).area();
    const double iou = inter / (r.box.area() + box.area() - inter);
    if (iou > best_iou) {
      best_iou = iou;
      best = &r;
    }
  }
  *iou_out = best_iou;
  return best;
}

TEST(Preprocess, ComputesEdgesHsvAndGradientOnce) {
  const cv::Mat img = draw_scene(DrawnScene{});
  const Preprocessed p = preprocess(img);
  EXPECT_EQ(p.grey.size(), img.size());
  EXPECT_EQ(p.gradient.type(), CV_32F);
  EXPECT_EQ(p.hsv.size(), cv::Size(320, 240));
  EXPECT_EQ(p.edges_small.size(), cv::Size(320, 240));
  // The leaf's left edge (x = 250) is an edge; the middle of the wall is not.
  EXPECT_GT(cv::countNonZero(p.edges(cv::Rect(247, 200, 6, 40))), 30);
  EXPECT_EQ(cv::countNonZero(p.edges(cv::Rect(40, 40, 60, 60))), 0);
  EXPECT_THROW(preprocess(cv::Mat(10, 10, CV_8U)), std::invalid_argument);
}

TEST(RegionGrowing, DoorWithFrameAndHighlightIsOneRegionWithTheRightBox) {
  DrawnScene scene;
  scene.doors[0].highlight_gain = 45.0;
  const cv::Mat img = draw_scene(scene);
  const Preprocessed p = preprocess(img);
  const Segmentation seg = grow_regions(p);
  double iou = 0.0;
  const Region* door = best_overlap(seg, scene.doors[0].leaf, &iou);
  ASSERT_NE(door, nullptr);
  EXPECT_GT(iou, 0.93) << door->box;
  EXPECT_NEAR(door->box.x, 250, 2);
  EXPECT_NEAR(door->box.y, 110, 2);
  EXPECT_NEAR(door->box.br().x, 370, 2);
  EXPECT_NEAR(door->box.br().y, 380, 2);
  EXPECT_GT(door->fill, 0.9f);
  // Blue: hue about 220 degrees.
  EXPECT_NEAR(door->mean_hsv[0], 222.0, 8.0);
  // The wall and the frame are regions of their own.
  const cv::Point wall(60, 60), frame(244, 200);
  const int wl = seg.labels.at<int>(wall.y / 2, wall.x / 2);
  const int fl = seg.labels.at<int>(frame.y / 2, frame.x / 2);
  EXPECT_NE(wl, door->label);
  EXPECT_NE(fl, door->label);
}

TEST(RegionGrowing, SharpHighlightIsAFalseBoundaryRemovedAtLevelTwo) {
  // A brighter stripe with a 2-pixel ramp: level 1 stops at it (a colour step), the weak
  // gradient along it lets level 2 merge it back into the door.
  DrawnScene scene;
  scene.doors[0].highlight = false;
  cv::Mat img = draw_scene(scene);
  const cv::Rect& leaf = scene.doors[0].leaf;
  cv::Mat stripe = img(cv::Rect(leaf.x + 30, leaf.y, 14, leaf.height));
  for (int y = 0; y < stripe.rows; ++y)
    for (int x = 0; x < stripe.cols; ++x) {
      const int edge = std::min(x, stripe.cols - 1 - x);
      const double gain = 18.0 * std::min(1.0, (edge + 1) / 3.0);
      cv::Vec3b& px = stripe.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) px[c] = cv::saturate_cast<std::uint8_t>(px[c] + gain);
    }
  const Preprocessed p = preprocess(img);
  const Segmentation seg = grow_regions(p);
  double iou = 0.0;
  const Region* door = best_overlap(seg, leaf, &iou);
  ASSERT_NE(door, nullptr);
  EXPECT_GT(iou, 0.93) << door->box;
  EXPECT_GE(door->level1_parts, 2);
  EXPECT_GE(seg.false_boundaries_removed, 1);
}

TEST(RegionGrowing, AFaintButSharpOutlineBetweenGreysIsKept) {
  // A grey door in a dark grey frame, standing on grey carpet (no frame below it): grey
  // regions told apart by brightness only, across boundaries whose gradient is below the
  // weak-gradient limit. Each is one sharp step carrying the sides' whole brightness
  // difference, which says outline, not light fall-off.
  DrawnScene scene;
  scene.doors[0].highlight = false;
  scene.doors[0].leaf_bgr = cv::Scalar(110, 108, 106);
  scene.doors[0].frame_bgr = cv::Scalar(60, 60, 60);
  const cv::Rect& leaf = scene.doors[0].leaf;
  scene.floor_row = leaf.y + leaf.height;
  const Preprocessed p = preprocess(draw_scene(scene));
  double iou = 0.0;
  const Region* door = best_overlap(grow_regions(p), leaf, &iou);
  ASSERT_NE(door, nullptr);
  EXPECT_GT(iou, 0.9) << door->box;
  EXPECT_GT(door->fill, 0.9);

  // Merging on the weak gradient alone fuses the door with its neighbours (the test's door
  // is mergeable, so the rule is what keeps it).
  RegionGrowingOptions weak_gradient_alone;
  weak_gradient_alone.sharp_step_gradient = 1e9f;
  const Region* merged = best_overlap(grow_regions(p, weak_gradient_alone), leaf, &iou);
  ASSERT_NE(merged, nullptr);
  EXPECT_LT(merged->fill, 0.5) << merged->box;
}

TEST(RegionGrowing, NightImageKeepsTheDoorApartFromTheWall) {
  DrawnScene scene;
  scene.brightness = 0.35;
  scene.doors[0].leaf_bgr = cv::Scalar(165, 160, 160);  // grey door
  scene.doors[0].frame_bgr = cv::Scalar(60, 60, 60);    // dark frame
  const Preprocessed p = preprocess(draw_scene(scene));
  const Segmentation seg = grow_regions(p);
  double iou = 0.0;
  const Region* door = best_overlap(seg, scene.doors[0].leaf, &iou);
  ASSERT_NE(door, nullptr);
  EXPECT_GT(iou, 0.9) << door->box;
}

}  // namespace region_growing_test
}  // namespace comap::master::landmarks
