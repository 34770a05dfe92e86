// The measurement of a synthetic planar rectangle, 0.9 m wide and 2.0 m tall, painted on a
// wall and seen by the RoSi: its width, height, normal, distance and view angle, its edges
// from the boundary returns, its flush surroundings and its fill; seen from the front and
// with the wall turned 30 deg (the side view rotated to the front).
#include "region_measurement.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace comap::slave {
namespace region_measurement_test {

constexpr double kDeg = M_PI / 180.0;
constexpr double kWidth = 0.9, kHeight = 2.0;

// The wall through (3, 0, 0) with normal -n (n faces the sensor at the origin: n = -x turned
// by `yaw` about z); the rectangle is centred there, its sides along the wall's in-plane
// axes. `hole`: a 0.5 m square in the middle that is not part of the region (a frame).
struct Wall {
  Eigen::Vector3d n, u, v;  // towards the sensor, right as seen from the sensor, up
  range::RangeImage image;
  RangeRegions regions;
  int rectangle_beams = 0, hole_beams = 0;  // the beams that meet the rectangle, the hole
};

Wall make_wall(double yaw, bool hole = false) {
  Wall w;
  w.n = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(-1.0, 0.0, 0.0);
  w.v = Eigen::Vector3d::UnitZ();
  w.u = w.v.cross(w.n);
  const Eigen::Vector3d centre(3.0, 0.0, 0.0);
  range::RangeImage& image = w.image;
  image = range::RosiModel{}.empty_image();
  image.colours_rgb.assign(3 * image.size(), 200);
  image.colour_seen.assign(image.size(), 1);
  RangeRegions& regions = w.regions;
  regions.label.assign(image.size(), -1);
  regions.core.assign(image.size(), 0);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const int i = r * image.cols + c;
      const Eigen::Vector3d d =
          range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]).cast<double>();
      const double t = w.n.dot(centre) / w.n.dot(d);
      if (!(t > 0.0) || t > 8.0) continue;
      image.ranges[i] = static_cast<float>(t);
      const Eigen::Vector3d q = t * d - centre;
      const double a = q.dot(w.u), b = q.dot(w.v);
      const bool inside = std::abs(a) < kWidth / 2 && std::abs(b) < kHeight / 2;
      const bool in_hole = hole && std::abs(a) < 0.25 && std::abs(b) < 0.25;
      w.rectangle_beams += inside;
      w.hole_beams += inside && in_hole;
      if (!inside || in_hole) continue;
      regions.label[i] = 0;
      regions.core[i] = 1;
      regions.order.push_back(i);
      for (int ch = 0; ch < 3; ++ch) image.colours_rgb[3 * i + ch] = ch == 0 ? 180 : 30;
    }
  const int n = static_cast<int>(regions.order.size());
  regions.regions.push_back({0, n, n, false});
  return w;
}

struct Measured {
  RegionMeasurement m;
  double fill = 0.0;
};

Measured measure(const Wall& w) {
  const FeatureExtractionOptions options;
  const TexturedReturns returns(w.image, options.continuity());
  RegionMeasurer measurer(returns, w.regions, options);
  Measured out;
  out.m = measurer.measure(0, Eigen::Vector3d::UnitZ());
  out.fill = measurer.fill(0, out.m);
  return out;
}

void expect_rectangle(const Wall& w, const RegionMeasurement& m) {
  EXPECT_NEAR(m.width(), kWidth, 0.01);
  EXPECT_NEAR(m.height(), kHeight, 0.01);
  EXPECT_GT(m.n.dot(w.n), 0.9999) << m.n.transpose();
  EXPECT_NEAR(m.u.dot(w.u), 1.0, 1e-4);
  EXPECT_NEAR(m.v.dot(w.v), 1.0, 1e-4);
  EXPECT_LT(m.rms, 1e-4);
  EXPECT_LT(m.sin_tilt, 1e-4);
  EXPECT_TRUE(m.centre().isApprox(Eigen::Vector3d(3.0, 0.0, 0.0), 0.01)) << m.centre().transpose();
  EXPECT_NEAR(m.distance, 3.0, 0.02);
  EXPECT_EQ(m.edges_observed, 4);
  EXPECT_EQ(m.mean_rgb, (std::array<std::uint8_t, 3>{180, 30, 30}));
  // The wall goes on in the plane beyond the left, right and top edges.
  for (const int side : {0, 1, 3}) {
    EXPECT_GT(m.around[side], 10) << side;
    EXPECT_EQ(m.around_flush[side], m.around[side]) << side;
  }
}

TEST(RegionMeasurement, RectangleFacingTheSensor) {
  const Wall w = make_wall(0.0);
  const Measured s = measure(w);
  expect_rectangle(w, s.m);
  EXPECT_NEAR(s.m.view_angle, 0.0, 0.01);
  EXPECT_GT(s.fill, 0.97);
  EXPECT_EQ(s.m.fill, 1.0);  // measure() leaves the fill to fill()
}

TEST(RegionMeasurement, SideViewIsRotatedToTheFront) {
  const Wall w = make_wall(30.0 * kDeg);
  const Measured s = measure(w);
  expect_rectangle(w, s.m);
  // The centre is seen along x; the wall's normal is turned 30 deg from that.
  EXPECT_NEAR(s.m.view_angle, 30.0 * kDeg, 0.01);
  EXPECT_GT(s.fill, 0.97);
}

TEST(RegionMeasurement, AFrameCoversLittleOfItsRectangle) {
  // The hole is around the rotation axis, where the beams are densest: it takes more of the
  // beams than of the area.
  const Wall w = make_wall(0.0, true);
  const Measured s = measure(w);
  EXPECT_NEAR(s.m.width(), kWidth, 0.03);
  EXPECT_NEAR(s.m.height(), kHeight, 0.03);
  const double expected = 1.0 - static_cast<double>(w.hole_beams) / w.rectangle_beams;
  EXPECT_LT(expected, 0.75);
  EXPECT_NEAR(s.fill, expected, 0.02);
}

}  // namespace region_measurement_test
}  // namespace comap::slave
