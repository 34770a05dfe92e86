#include "landmarks/disparity_plane.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace disparity_plane_test {

// Points on d = 0.05 u - 0.02 v + 12 along two vertical lines (a face's two sides).
std::vector<DisparityPoint> two_sides(bool left, bool right) {
  std::vector<DisparityPoint> pts;
  for (int v = 100; v < 300; v += 10)
    for (double u : {200.0, 260.0})
      if ((u == 200.0 && left) || (u == 260.0 && right))
        pts.push_back({u, static_cast<double>(v), 0.05 * u - 0.02 * v + 12.0});
  return pts;
}

TEST(DisparityPlane, FitIgnoresOutliers) {
  std::vector<DisparityPoint> pts = two_sides(true, true);
  const std::size_t clean = pts.size();
  pts[3].d += 5.0;  // mismatches
  pts[11].d -= 8.0;
  const PlaneFit f = fit_plane(pts, true, 15.0);
  EXPECT_NEAR(f.plane.a, 0.05, 1e-6);
  EXPECT_NEAR(f.plane.b, -0.02, 1e-6);
  EXPECT_NEAR(f.plane.c, 12.0, 1e-4);
  EXPECT_EQ(f.inliers, static_cast<int>(clean) - 2);
  EXPECT_LT(f.rms, 1e-6);
}

TEST(DisparityPlane, OneSideGivesNoSlopeAlongU) {
  const PlaneFit f = fit_plane(two_sides(true, false), false, 20.0);
  EXPECT_EQ(f.plane.a, 0.0);
  EXPECT_NEAR(f.plane.b, -0.02, 1e-6);
  EXPECT_NEAR(f.plane.at(200.0, 150.0), 0.05 * 200.0 - 0.02 * 150.0 + 12.0, 1e-4);
}

TEST(DisparityPlane, PriorWeightsPullTheFit) {
  // Two groups 0.2 px apart (within the Huber width): the fit lies near the heavy one.
  std::vector<DisparityPoint> pts;
  for (int v = 0; v < 20; ++v) {
    pts.push_back({0.0, static_cast<double>(v), 10.0, 1.0});
    pts.push_back({0.0, static_cast<double>(v), 10.2, 0.1});
  }
  const PlaneFit f = fit_plane(pts, false, 10.0);
  EXPECT_NEAR(f.plane.c, 10.0 + 0.2 * 0.1 / 1.1, 1e-6);
}

}  // namespace disparity_plane_test
}  // namespace comap::master::landmarks
