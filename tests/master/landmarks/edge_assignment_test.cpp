// Edge assignment on a small drawn image: a one-pixel edge line between a red and a blue
// region.
#include "landmarks/edge_assignment.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace comap::master::landmarks {
namespace edge_assignment_test {

constexpr int kWidth = 9, kHeight = 5, kEdge = 4;

int pixel(int x, int y) { return y * kWidth + x; }

struct Scene {
  cv::Mat hsv = cv::Mat(kHeight, kWidth, CV_8UC3);
  cv::Mat edges = cv::Mat(kHeight, kWidth, CV_8U, cv::Scalar(0));
  Scene(const cv::Scalar& left, const cv::Scalar& line, const cv::Scalar& right) {
    hsv.colRange(0, kEdge).setTo(left);
    hsv.col(kEdge).setTo(line);
    hsv.colRange(kEdge + 1, kWidth).setTo(right);
    edges.col(kEdge).setTo(255);
  }
  // Labels after assignment, with the two regions the two sides of the line.
  std::vector<int> assigned() const {
    const ConeFeatures f = cone_features(hsv, edges, 1.0f, 0.5f);
    UnionFind forest(kWidth * kHeight);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        if (x != kEdge) forest.unite(pixel(x < kEdge ? 0 : kEdge + 1, 0), pixel(x, y));
    DenseLabels labels = dense_labels(f.edge, forest);
    EXPECT_EQ(labels.roots.size(), 2u);
    EXPECT_EQ(labels.label[pixel(kEdge, 2)], -1);
    assign_edge_pixels(f, labels.label);
    return labels.label;
  }
};

const cv::Scalar kRed(0, 200, 160), kBlue(110, 200, 160);

TEST(EdgeAssignment, AnEdgePixelGoesToTheNeighbourOfTheClosestColour) {
  const cv::Scalar reddish(2, 180, 150), bluish(108, 180, 150);
  const std::vector<int> to_blue = Scene(kRed, bluish, kBlue).assigned();
  const std::vector<int> to_red = Scene(kRed, reddish, kBlue).assigned();
  for (int y = 0; y < kHeight; ++y) {
    EXPECT_EQ(to_blue[pixel(kEdge, y)], to_blue[pixel(kEdge + 1, y)]) << y;
    EXPECT_EQ(to_red[pixel(kEdge, y)], to_red[pixel(kEdge - 1, y)]) << y;
  }
  EXPECT_NE(to_red[pixel(0, 0)], to_red[pixel(kWidth - 1, 0)]);
}

TEST(EdgeAssignment, DenseLabelsAreNumberedInScanOrder) {
  UnionFind forest(6);
  forest.unite(4, 5);
  forest.unite(1, 2);
  const std::vector<std::uint8_t> edge = {0, 0, 0, 1, 0, 0};
  const DenseLabels labels = dense_labels(edge, forest);
  EXPECT_EQ(labels.label, (std::vector<int>{0, 1, 1, -1, 2, 2}));
  EXPECT_EQ(labels.roots, (std::vector<int>{0, 1, 4}));
}

TEST(EdgeAssignment, TwoPassesCrossALineTwoPixelsThick) {
  ConeFeatures f;
  f.width = 4;
  f.height = 1;
  f.a = {0, 0, 0, 0};
  f.b = {0, 0, 0, 0};
  f.v = {0, 0, 0, 0};
  std::vector<int> label = {0, -1, -1, -1};
  assign_edge_pixels(f, label, 1);
  EXPECT_EQ(label, (std::vector<int>{0, 0, -1, -1}));
  assign_edge_pixels(f, label, 1);
  EXPECT_EQ(label, (std::vector<int>{0, 0, 0, -1}));
}

}  // namespace edge_assignment_test
}  // namespace comap::master::landmarks
