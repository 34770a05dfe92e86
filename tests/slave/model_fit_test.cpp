// Algorithm 2 on measured regions made by hand: a red door-sized region fits the red door
// model, and each way of being no door is rejected with its own RegionRejection, checked in
// the documented order; the best of several models is the one that got furthest.
#include "model_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

namespace comap::slave {
namespace model_fit_test {

constexpr double kDeg = M_PI / 180.0;

FeatureModel red_door() {
  FeatureModel m;
  m.name = "door-red";
  m.feature_class = "door";
  m.size = {0.90, 2.05};
  m.colour = {180, 30, 35};
  m.chroma_tolerance = 0.07;
  m.brightness_tolerance = 2.3;
  m.min_distance = 1.9;
  m.max_distance = 8.1;
  m.flush = true;
  return m;
}

// A red region of the door's size, 4 m ahead, facing the sensor, in its wall.
RegionMeasurement door_region() {
  RegionMeasurement s;
  s.n = -Eigen::Vector3d::UnitX();
  s.v = Eigen::Vector3d::UnitZ();
  s.u = s.v.cross(s.n);
  s.centroid = Eigen::Vector3d(4.0, 0.0, 0.0);
  s.left = -0.45;
  s.right = 0.45;
  s.bottom = -1.025;
  s.top = 1.025;
  s.rms = 0.004;
  s.distance = 4.0;
  s.edges_observed = 4;
  s.fill = 0.98;
  for (const int side : {0, 1, 3}) s.around[side] = s.around_flush[side] = 20;
  s.colour = robust_colour(180, 30, 35);
  s.mean_rgb = {180, 30, 35};
  return s;
}

ModelFit fit(const RegionMeasurement& s, const FeatureModel& m = red_door()) {
  return fit_model(m, s, FeatureExtractionOptions{});
}

TEST(ModelFit, TheDoorFits) {
  const ModelFit f = fit(door_region());
  EXPECT_EQ(f.failure, RegionRejection::none) << f.detail;
  EXPECT_EQ(f.level, 10);
  EXPECT_NEAR(f.score, 0.0, 1e-3);
  EXPECT_TRUE(f.detail.empty());
}

TEST(ModelFit, EachWayOfBeingNoDoorHasItsRejection) {
  struct Case {
    const char* what;
    std::function<void(RegionMeasurement&)> change;
    RegionRejection rejection;
    int level;
  };
  const Case cases[] = {
      {"lying", [](RegionMeasurement& s) { s.sin_tilt = std::sin(20 * kDeg); },
       RegionRejection::not_upright, 0},
      {"wide",
       [](RegionMeasurement& s) {
         s.left = -1.2;
         s.right = 1.2;
       },
       RegionRejection::wider_than_tall, 1},
      {"oblique", [](RegionMeasurement& s) { s.view_angle = 75 * kDeg; },
       RegionRejection::grazing_view, 2},
      {"grey", [](RegionMeasurement& s) { s.colour = robust_colour(120, 120, 120); },
       RegionRejection::no_colour_match, 3},
      {"bumpy", [](RegionMeasurement& s) { s.rms = 0.05; }, RegionRejection::not_planar, 4},
      {"a frame", [](RegionMeasurement& s) { s.fill = 0.5; }, RegionRejection::hollow, 5},
      {"a cabinet", [](RegionMeasurement& s) { s.around_flush[1] = 3; }, RegionRejection::not_flush,
       6},
      {"small",
       [](RegionMeasurement& s) {
         s.bottom = -0.7;
         s.top = 0.7;
       },
       RegionRejection::size, 7},
      {"narrow",
       [](RegionMeasurement& s) {
         s.left = -0.405;  // 0.81 x 2.14 m: within the size tolerance, 16% too slim
         s.right = 0.405;
         s.bottom = -1.07;
         s.top = 1.07;
       },
       RegionRejection::ratio, 8},
      {"far", [](RegionMeasurement& s) { s.distance = 9.0; }, RegionRejection::distance, 9},
  };
  for (const Case& c : cases) {
    RegionMeasurement s = door_region();
    c.change(s);
    const ModelFit f = fit(s);
    EXPECT_EQ(f.failure, c.rejection) << c.what << ": " << f.detail;
    EXPECT_EQ(f.level, c.level) << c.what;
    EXPECT_EQ(f.detail.rfind("door-red: ", 0), 0u) << c.what << ": " << f.detail;
  }
}

TEST(ModelFit, ModelsThatAreNotUprightSkipTheUprightChecks) {
  FeatureModel mat = red_door();
  mat.upright = false;
  mat.flush = false;
  RegionMeasurement s = door_region();
  s.sin_tilt = 1.0;  // lying on the floor
  EXPECT_EQ(fit(s, mat).failure, RegionRejection::none);
  EXPECT_EQ(fit(s).failure, RegionRejection::not_upright);
}

TEST(ModelFit, TheBestModelGotFurthest) {
  FeatureModel blue = red_door();
  blue.name = "door-blue";
  blue.colour = {30, 70, 170};
  FeatureModel small = red_door();
  small.name = "door-small";
  small.size = {0.6, 1.4};
  const std::vector<FeatureModel> models = {blue, small, red_door()};
  const FeatureExtractionOptions options;
  const ModelChoice choice = best_model(models, door_region(), options);
  EXPECT_EQ(choice.model, 2);
  EXPECT_EQ(choice.fit.failure, RegionRejection::none);
  // Without the red door the small one got furthest (past the colour, to the size).
  const ModelChoice second = best_model({blue, small}, door_region(), options);
  EXPECT_EQ(second.model, 1);
  EXPECT_EQ(second.fit.failure, RegionRejection::size) << second.fit.detail;
}

TEST(ModelFit, TheFillMattersOnlyForARegionAModelCouldTake) {
  const std::vector<FeatureModel> doors = {red_door()};
  const FeatureExtractionOptions options;
  RegionMeasurement s = door_region();
  EXPECT_TRUE(fill_matters(doors, s, options));
  s.left = -1.2;
  s.right = 1.2;  // wider than tall: no upright model takes it
  EXPECT_FALSE(fill_matters(doors, s, options));
  FeatureModel mat = red_door();
  mat.upright = false;
  EXPECT_TRUE(fill_matters({red_door(), mat}, s, options));
}

TEST(ModelFit, RejectionsHaveNames) {
  EXPECT_STREQ(to_string(RegionRejection::none), "none");
  EXPECT_STREQ(to_string(RegionRejection::not_flush), "not_flush");
  EXPECT_STREQ(to_string(RegionRejection::distance), "distance");
}

}  // namespace model_fit_test
}  // namespace comap::slave
