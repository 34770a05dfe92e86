#include "landmarks/surroundings_plane.h"

#include <gtest/gtest.h>

#include "stereo_scene.h"

namespace comap::master::landmarks {
namespace surroundings_plane_test {

using testing::SlantedScene;

struct Flush {
  SlantedScene scene;
  cv::Mat left, right;
  cv::Rect box;
  Flush() {
    scene.slope = 0.01;  // a wall slightly slanted, the face flush in it
    scene.offset = 14.0;
    left = testing::draw(scene, false, 7);
    right = testing::draw(scene, true, 8);
    box = testing::face_box(scene);
  }
  double truth(double u) const { return scene.slope * u + scene.offset; }
  // Outline points on both sides at disparity `d` (the truth plus `error`).
  std::vector<DisparityPoint> outline(double error) const {
    std::vector<DisparityPoint> pts;
    for (int v = box.y + 10; v < box.br().y - 10; v += 10)
      for (int u : {box.x, box.br().x}) pts.push_back({double(u), double(v), truth(u) + error});
    return pts;
  }
};

const Flush& flush() {
  static const Flush f;
  return f;
}

TEST(SurroundingsPlane, TexturePatchesBesideAndAboveTheFaceLieOnTheWall) {
  const Flush& f = flush();
  const DisparityPlane plane{f.scene.slope, 0.0, f.scene.offset};
  const auto pts = surroundings_points(f.left, f.right, f.box, plane, RegionStereoOptions{});
  ASSERT_GT(pts.size(), 50u);
  int above = 0, beside = 0;
  for (const DisparityPoint& p : pts) {
    EXPECT_NEAR(p.d, f.truth(p.u), 0.3) << p.u << " " << p.v;
    EXPECT_FALSE(f.box.contains(cv::Point(int(p.u), int(p.v))));
    (p.v < f.box.y ? above : beside) += 1;
  }
  EXPECT_GT(above, 0);
  EXPECT_GT(beside, 0);
}

TEST(SurroundingsPlane, AFlushFaceTakesItsWallsPlane) {
  const Flush& f = flush();
  const auto outline = f.outline(0.2);  // the outline's quantisation error
  const DisparityPlane outline_plane{f.scene.slope, 0.0, f.scene.offset + 0.2};
  const double dc = outline_plane.at(f.box.x + 0.5 * f.box.width, 240.0);
  const SurroundingsPlane s = surroundings_plane(f.left, f.right, f.box, outline, outline_plane, dc,
                                                 true, true, RegionStereoOptions{});
  ASSERT_TRUE(s.ok);
  EXPECT_GE(s.points, RegionStereoOptions{}.min_surround_points);
  for (double u : {200.0, 230.0, 260.0}) EXPECT_NEAR(s.plane.at(u, 240.0), f.truth(u), 0.1) << u;
}

TEST(SurroundingsPlane, AFaceOffTheWallKeepsItsOutlinesPlane) {
  // The outline says 2 px nearer than the wall (a box standing in front of it); the wall's
  // patches are still within the search around the outline's plane.
  const Flush& f = flush();
  const auto outline = f.outline(2.0);
  const DisparityPlane outline_plane{f.scene.slope, 0.0, f.scene.offset + 2.0};
  const double dc = outline_plane.at(f.box.x + 0.5 * f.box.width, 240.0);
  const RegionStereoOptions o;
  const SurroundingsPlane s =
      surroundings_plane(f.left, f.right, f.box, outline, outline_plane, dc, true, true, o);
  EXPECT_GE(s.points, o.min_surround_points);  // the wall is there to be matched...
  EXPECT_FALSE(s.ok);                          // ...but the face is not flush with it
}

}  // namespace surroundings_plane_test
}  // namespace comap::master::landmarks
