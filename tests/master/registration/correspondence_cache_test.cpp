#include "registration/correspondence_cache.h"

#include <gtest/gtest.h>

#include "master/registration/synthetic_scene.h"

namespace comap::master::registration {
namespace correspondence_cache_test {

using namespace testing;

// Source points moved by shrinking steps under a shrinking D_max that crosses from the coarse
// to the fine level, as registration moves them: at every step the cache answers what a fresh
// search answers, and it does skip searches once the steps are small.
TEST(CorrespondenceCache, AnswersAsAFreshSearchWhileTheQueriesMove) {
  std::mt19937 rng(11);
  const auto patches = room_patches();
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(patches, 60000, 0.01, rng));
  auto source = sample_patches(patches, 3000, 0.01, rng);
  // A tenth of the points off every surface: queries with nothing near them.
  add_outliers(source, 0.1, {-0.5, -0.5, -0.5}, {6.5, 5.5, 3.0}, rng);
  CorrespondenceCache cache;
  cache.reset(source.size());
  std::normal_distribution<double> step(0.0, 1.0);
  Eigen::Isometry3d T = pose_from(0.12, -0.08, 0.03, 1, -1, 3);
  const float margin_fraction = 0.25f;
  const float schedule[] = {1.0f, 0.6f, 0.3f, 0.25f, 0.2f, 0.15f, 0.12f, 0.1f, 0.1f, 0.1f, 0.1f};
  std::size_t reused_before_last_steps = 0;
  int iteration = 0;
  for (const float d_max : schedule) {
    // Steps shrink by half each iteration, from ~4 cm: a converging registration.
    const double scale = 0.04 / (1 << std::min(iteration, 12));
    T = pose_from(scale * step(rng), scale * step(rng), scale * step(rng), scale * 10 * step(rng),
                  scale * 10 * step(rng), scale * 10 * step(rng)) *
        T;
    const Eigen::Isometry3f Tf = T.cast<float>();
    if (iteration == 7) reused_before_last_steps = cache.reused();
    for (std::size_t i = 0; i < source.size(); ++i) {
      const Eigen::Vector3f q = Tf * source[i];
      float d2_cache = 0, d2_fresh = 0;
      const std::int32_t a = cache.nearest(target, i, q, d_max, margin_fraction * d_max, &d2_cache);
      const std::int32_t b = target.nearest(q, d_max, &d2_fresh);
      ASSERT_EQ(a >= 0, b >= 0) << "iteration " << iteration << " point " << i;
      if (a >= 0) {
        // The same point, or one exactly as near (a tie).
        EXPECT_NEAR(d2_cache, d2_fresh, 1e-9f) << "iteration " << iteration << " point " << i;
        if (a != b) {
          EXPECT_EQ(target.points()[a], target.points()[b]);
        }
      }
    }
    ++iteration;
  }
  std::printf("[ measured ] %zu searches, %zu answers reused (%zu in the last three steps)\n",
              cache.searches(), cache.reused(), cache.reused() - reused_before_last_steps);
  EXPECT_GT(cache.reused() - reused_before_last_steps, 3 * source.size() / 2);
  EXPECT_GT(cache.searches(), source.size());  // the first steps searched
}

TEST(CorrespondenceCache, ResetForgetsThePreviousQueries) {
  std::mt19937 rng(12);
  const RegistrationTarget target =
      RegistrationTarget::build(sample_patches(room_patches(), 20000, 0.01, rng));
  CorrespondenceCache cache;
  cache.reset(1);
  float d2 = 0;
  const Eigen::Vector3f on_floor(3.0f, 2.5f, 0.0f);
  ASSERT_GE(cache.nearest(target, 0, on_floor, 0.1f, 0.025f, &d2), 0);
  EXPECT_GE(cache.nearest(target, 0, on_floor, 0.1f, 0.025f, &d2), 0);
  EXPECT_EQ(cache.searches(), 1u);
  EXPECT_EQ(cache.reused(), 1u);
  cache.reset(1);
  EXPECT_EQ(cache.searches() + cache.reused(), 0u);
  // Far above the floor: nothing near, and the answer comes from a search.
  EXPECT_LT(cache.nearest(target, 0, Eigen::Vector3f(3.0f, 2.5f, 1.5f), 0.1f, 0.025f, &d2), 0);
  EXPECT_EQ(cache.searches(), 1u);
}

}  // namespace correspondence_cache_test
}  // namespace comap::master::registration
