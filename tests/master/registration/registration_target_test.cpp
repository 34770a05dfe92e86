#include "registration/registration_target.h"

#include <gtest/gtest.h>

#include "master/registration/synthetic_scene.h"

namespace comap::master::registration {
namespace registration_target_test {

using namespace testing;

// nearest() against brute force, for queries on and off the surfaces and across voxel faces.
TEST(RegistrationTarget, NearestIsExactWithinTheFineCell) {
  std::mt19937 rng(5);
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(room_patches(), 30000, 0.01, rng));
  ASSERT_GT(target.size(), 1000u);
  std::uniform_real_distribution<float> u(-0.5f, 6.5f);
  int found = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3f q(u(rng), u(rng) * 5.0f / 6.0f, u(rng) * 2.5f / 6.0f);
    const float max_distance = static_cast<float>(target.options().fine_search_cell_size);
    float d2;
    const int k = target.nearest(q, max_distance, &d2);
    int best = -1;
    float best2 = max_distance * max_distance;
    for (std::size_t j = 0; j < target.size(); ++j) {
      const float e2 = (target.points()[j] - q).squaredNorm();
      if (e2 < best2) {
        best2 = e2;
        best = static_cast<int>(j);
      }
    }
    ASSERT_EQ(k, best) << "query " << q.transpose();
    found += k >= 0;
  }
  EXPECT_GT(found, 200);  // the test saw hits, not only misses
}

// The floor's normals are vertical, the walls' horizontal; box edges are dropped.
TEST(RegistrationTarget, NormalsFollowTheSurfaces) {
  std::mt19937 rng(6);
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(room_patches(), 60000, 0.01, rng));
  int floor_points = 0;
  for (std::size_t i = 0; i < target.size(); ++i) {
    const Eigen::Vector3f& p = target.points()[i];
    EXPECT_NEAR(target.normals()[i].norm(), 1.0f, 1e-4f);
    if (p.z() < 0.03f && p.x() > 0.3f && p.x() < 0.8f && p.y() > 0.3f && p.y() < 4.7f) {
      EXPECT_GT(std::abs(target.normals()[i].z()), 0.99f) << p.transpose();
      ++floor_points;
    }
  }
  EXPECT_GT(floor_points, 100);
}

TEST(RegistrationTarget, RefusesNonsenseOptions) {
  TargetOptions options;
  options.normal_radius = -1.0;
  EXPECT_THROW(RegistrationTarget::build({}, options), std::invalid_argument);
}

}  // namespace registration_target_test
}  // namespace comap::master::registration
