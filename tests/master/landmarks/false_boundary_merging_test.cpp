// Level-2 merging on small drawn images: two level-1 regions (the left and right halves of
// the image) and a gradient image drawn along their shared boundary.
#include "landmarks/false_boundary_merging.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace comap::master::landmarks {
namespace false_boundary_merging_test {

constexpr int kWidth = 20, kHeight = 10, kSplit = 10;

int pixel(int x, int y) { return y * kWidth + x; }

struct Halves {
  cv::Mat hsv = cv::Mat(kHeight, kWidth, CV_8UC3);
  cv::Mat gradient = cv::Mat(kHeight, kWidth, CV_32F, cv::Scalar(5.0f));
  std::vector<std::uint8_t> edge = std::vector<std::uint8_t>(kWidth * kHeight, 0);
  UnionFind forest = UnionFind(kWidth * kHeight);

  // Left half in `left`, right half in `right` (OpenCV HSV).
  Halves(const cv::Scalar& left, const cv::Scalar& right) {
    hsv.colRange(0, kSplit).setTo(left);
    hsv.colRange(kSplit, kWidth).setTo(right);
  }
  void boundary_gradient(float g) {
    gradient.col(kSplit - 1).setTo(g);
    gradient.col(kSplit).setTo(g);
  }
  // Runs level 2; true when the halves became one region.
  // The level-1 regions are the halves' pixels that are no edge pixels.
  bool merged(const RegionGrowingOptions& options = {}) {
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        if (!edge[pixel(x, y)]) forest.unite(pixel(x < kSplit ? 0 : kSplit + 1, 0), pixel(x, y));
    const cv::Mat bgr(kHeight, kWidth, CV_8UC3, cv::Scalar(0, 0, 0));
    std::vector<RegionColour> colours = region_colours(hsv, bgr, edge, forest);
    merging = merge_false_boundaries(gradient, edge, options, forest, colours);
    return forest.find(pixel(0, 0)) == forest.find(pixel(kWidth - 1, 0));
  }
  BoundaryMerging merging;
};

// Two blues differing in brightness only (a light fall-off): compatible colours.
const cv::Scalar kBlue(110, 200, 150), kDarkerBlue(110, 200, 120), kRed(0, 200, 150);

TEST(FalseBoundaryMerging, MergesTwoHalvesSplitByAWeakGradient) {
  Halves h(kBlue, kDarkerBlue);
  h.boundary_gradient(30.0f);
  EXPECT_TRUE(h.merged());
  EXPECT_EQ(h.merging.merged, 1);
  EXPECT_FLOAT_EQ(h.merging.weak_gradient, RegionGrowingOptions{}.weak_gradient);
}

TEST(FalseBoundaryMerging, KeepsAStrongOutline) {
  Halves h(kBlue, kDarkerBlue);
  h.boundary_gradient(200.0f);
  EXPECT_FALSE(h.merged());
  EXPECT_EQ(h.merging.merged, 0);
}

TEST(FalseBoundaryMerging, MergesAcrossAThinEdgeLine) {
  Halves h(kBlue, kDarkerBlue);
  // A weak edge line between the halves, and the frame's real outlines (the bottom row),
  // whose strong gradients keep the weak limit at weak_gradient.
  for (int y = 0; y < kHeight; ++y) h.edge[pixel(kSplit, y)] = 1;
  for (int x = 0; x < kWidth; ++x) h.edge[pixel(x, kHeight - 1)] = 1;
  h.gradient.row(kHeight - 1).setTo(300.0f);
  h.boundary_gradient(30.0f);
  EXPECT_TRUE(h.merged());
  EXPECT_FLOAT_EQ(h.merging.weak_gradient, RegionGrowingOptions{}.weak_gradient);
}

TEST(FalseBoundaryMerging, KeepsColoursThatDisagree) {
  Halves h(kBlue, kRed);
  h.boundary_gradient(30.0f);
  EXPECT_FALSE(h.merged());
}

TEST(FalseBoundaryMerging, KeepsASharpStepBetweenGreys) {
  // Grey levels 110 and 100: a weak boundary either way, but one that carries the whole
  // brightness difference (gradient >= 2 x 10) is an outline, a smaller one a slow change.
  const cv::Scalar grey(0, 0, 110), darker_grey(0, 0, 100);
  Halves sharp(grey, darker_grey);
  sharp.boundary_gradient(40.0f);
  EXPECT_FALSE(sharp.merged());
  Halves slow(grey, darker_grey);
  slow.boundary_gradient(15.0f);
  EXPECT_TRUE(slow.merged());
}

TEST(FalseBoundaryMerging, TheWeakLimitFollowsTheFramesEdges) {
  RegionGrowingOptions options;
  std::vector<float> bright = {300, 400, 500};
  EXPECT_FLOAT_EQ(weak_gradient_limit(bright, options), options.weak_gradient);
  std::vector<float> dark = {60, 50, 70};  // a night frame: median 60
  EXPECT_FLOAT_EQ(weak_gradient_limit(dark, options), options.weak_fraction * 60.0f);
}

}  // namespace false_boundary_merging_test
}  // namespace comap::master::landmarks
