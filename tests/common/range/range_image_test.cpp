#include "range/range_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cloud/organized_cloud.h"

namespace comap::range {
namespace range_image_test {

TEST(RosiModel, EmptyImageHasThePaperShape) {
  const RangeImage image = RosiModel{}.empty_image();
  EXPECT_EQ(image.rows, 120);
  EXPECT_EQ(image.cols, 400);
  EXPECT_EQ(image.size(), 48000u);
  EXPECT_TRUE(image.is_consistent());
  EXPECT_NEAR(image.beam_angles[1] - image.beam_angles[0], 0.25 * M_PI / 180, 1e-6);
  EXPECT_NEAR(image.row_angles[1] - image.row_angles[0], 1.5 * M_PI / 180, 1e-6);
  EXPECT_NEAR(image.beam_angles.front(), -image.beam_angles.back(), 1e-6);
}

TEST(BeamPoint, KnownPointsRoundTrip) {
  // On the optical axis the rotation does not matter.
  EXPECT_TRUE(beam_point(2.0f, 0.0f, 1.0f).isApprox(Eigen::Vector3f(2, 0, 0)));
  // A beam at 90 deg in the unrotated row points along +y, after a quarter turn along +z.
  EXPECT_TRUE(beam_point(3.0f, M_PI / 2, 0.0f).isApprox(Eigen::Vector3f(0, 3, 0), 1e-5));
  EXPECT_NEAR(beam_point(3.0f, M_PI / 2, M_PI / 2).z(), 3.0f, 1e-5);

  // Any point inside the cone recovers its range, fan angle and rotation.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> r(0.2f, 8.0f), theta(0.01f, 0.87f), phi(0.0f, 3.1f);
  for (int i = 0; i < 1000; ++i) {
    const float d = r(rng), t = theta(rng), p = phi(rng);
    const Eigen::Vector3f q = beam_point(d, t, p);
    EXPECT_NEAR(q.norm(), d, 1e-4f);
    EXPECT_NEAR(std::acos(q.x() / q.norm()), t, 1e-3f);
    EXPECT_NEAR(std::atan2(q.z(), q.y()), p, 1e-3f);
  }
}

TEST(ToPoints, SkipsMissingReturnsAndKeepsRowOrder) {
  RosiModel model;
  model.rows = 3;
  model.beams = 4;
  RangeImage image = model.empty_image();
  image.ranges = {1, 0, 1, 1, 2, 2, std::nanf(""), 2, 3, 3, 3, -1};
  const auto points = to_points(image);
  ASSERT_EQ(points.size(), 9u);
  EXPECT_NEAR(points.front().norm(), 1.0f, 1e-6);
  EXPECT_NEAR(points.back().norm(), 3.0f, 1e-6);
}

TEST(OrganizedCloud, KeepsImageShapeWithNanForMissing) {
  RangeImage image = RosiModel{}.empty_image();
  image.ranges.assign(image.size(), 4.0f);
  image.ranges[5] = 0.0f;
  const auto cloud = pcl_bridge::to_organized_cloud(image);
  EXPECT_EQ(cloud.width, 400u);
  EXPECT_EQ(cloud.height, 120u);
  EXPECT_TRUE(std::isnan(cloud.at(5, 0).x));
  const auto& p = cloud.at(200, 60);
  EXPECT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 4.0f, 1e-5);
}

}  // namespace range_image_test
}  // namespace comap::range
