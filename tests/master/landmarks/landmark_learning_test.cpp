#include "landmarks/landmark_learning.h"

#include <gtest/gtest.h>

#include "measured_objects.h"

namespace comap::master::landmarks {
namespace landmark_learning_test {

TEST(LandmarkLearning, MeasuredObjectsGiveSizeColourAndHandleModels) {
  const LandmarkKnowledge k = testing::measured_knowledge();
  ASSERT_EQ(k.classes.size(), 2u);
  const ClassModel* door = k.find("door");
  const ClassModel* ext = k.find("fire_extinguisher");
  ASSERT_TRUE(door && ext);
  EXPECT_EQ(door->shape, Shape::rectangle);
  EXPECT_EQ(ext->shape, Shape::cylinder);
  EXPECT_EQ(door->examples, 2);
  EXPECT_NEAR(door->size_mean.x(), 0.95, 1e-9);
  EXPECT_LT(door->size_min.x(), 0.9);
  EXPECT_GT(door->size_max.y(), 2.1);
  EXPECT_TRUE(door->handle);
  EXPECT_FALSE(ext->handle);
  EXPECT_EQ(door->colours.size(), 2u);  // blue and red: two hue clusters
  EXPECT_EQ(ext->colours.size(), 1u);
  EXPECT_LT(ext->bottom_min, 0.0);
  EXPECT_GT(ext->bottom_max, 0.3);
  // Blue (hue ~223 deg) matches the door, not the extinguisher.
  EXPECT_NE(door->colour_match({223.0f, 210.0f, 150.0f}), nullptr);
  EXPECT_EQ(ext->colour_match({223.0f, 210.0f, 150.0f}), nullptr);
  EXPECT_NE(ext->colour_match({0.0f, 230.0f, 120.0f}), nullptr);
  // Darker (night) is still the same colour; a grey is not.
  EXPECT_NE(door->colour_match({223.0f, 200.0f, 70.0f}), nullptr);
  EXPECT_EQ(door->colour_match({223.0f, 20.0f, 150.0f}), nullptr);
}

TEST(LandmarkLearning, ObservedColoursClusterByHueAndSaturation) {
  std::vector<LabelledExample> ex;
  for (float h : {220.0f, 225.0f, 218.0f}) {
    LabelledExample e;
    e.landmark_class = "door";
    e.size = {0.9, 2.05};
    e.bottom_height = 0.0;
    e.observed_hsv = cv::Vec3f(h, 200.0f, 120.0f);
    e.fill = 0.95;
    ex.push_back(e);
  }
  LabelledExample grey = ex.front();
  grey.observed_hsv = cv::Vec3f(0.0f, 10.0f, 150.0f);  // achromatic
  ex.push_back(grey);
  LabelledExample pale = ex.front();
  pale.observed_hsv = cv::Vec3f(222.0f, 60.0f, 150.0f);  // same hue, far less saturated
  ex.push_back(pale);
  const LandmarkKnowledge k = learn_from_examples(ex);
  ASSERT_EQ(k.classes.size(), 1u);
  EXPECT_EQ(k.classes[0].colours.size(), 3u);
  EXPECT_NEAR(k.classes[0].min_fill, 0.85, 1e-9);
  EXPECT_THROW(learn_from_examples({LabelledExample{}}), std::invalid_argument);
}

TEST(LandmarkLearning, ManyPaintsMeanTheClassIsNotToldByColour) {
  std::vector<LabelledExample> ex;
  for (float h : {0.0f, 40.0f, 80.0f, 120.0f, 160.0f, 200.0f, 240.0f, 280.0f}) {
    LabelledExample e;
    e.landmark_class = "door";
    e.size = {0.9, 2.05};
    e.bottom_height = 0.0;
    e.observed_hsv = cv::Vec3f(h, 200.0f, 120.0f);
    e.fill = 0.95;
    ex.push_back(e);
  }
  LearningOptions o;
  o.max_colour_prototypes = 4;
  const LandmarkKnowledge k = learn_from_examples(ex, o);
  EXPECT_TRUE(k.classes[0].any_colour);
  EXPECT_TRUE(k.classes[0].colours.empty());
  o.max_colour_prototypes = 0;  // no limit: one prototype per paint
  const LandmarkKnowledge each = learn_from_examples(ex, o);
  EXPECT_FALSE(each.classes[0].any_colour);
  EXPECT_EQ(each.classes[0].colours.size(), 8u);
}

TEST(LandmarkLearning, HandlesInManyPlacesGiveNoHandleModel) {
  std::vector<LabelledExample> ex;
  for (int i = 0; i < 10; ++i) {
    LabelledExample e;
    e.landmark_class = "door";
    e.size = {0.9, 2.05};
    e.bottom_height = 0.0;
    // Levers at 0.9-1.1 m, some of them beside the meeting edge of a double door.
    e.handle = Eigen::Vector2d(0.9 + 0.022 * i, i % 3 == 0 ? 0.55 : 0.1);
    ex.push_back(e);
  }
  EXPECT_FALSE(learn_from_examples(ex).classes[0].handle);
  for (auto& e : ex) e.handle = Eigen::Vector2d(1.0 + 0.001 * e.handle->x(), 0.12);
  EXPECT_TRUE(learn_from_examples(ex).classes[0].handle);
}

TEST(LandmarkLearning, AHandleNeedsFourExamplesInFive) {
  std::vector<LabelledExample> ex(5);
  for (auto& e : ex) {
    e.landmark_class = "door";
    e.size = {0.9, 2.0};
  }
  for (int i = 0; i < 3; ++i) ex[i].handle = Eigen::Vector2d(1.0, 0.1);
  EXPECT_FALSE(learn_from_examples(ex).classes[0].handle);
  ex[3].handle = Eigen::Vector2d(1.04, 0.15);
  const ClassModel m = learn_from_examples(ex).classes[0];
  EXPECT_TRUE(m.handle);
  EXPECT_NEAR(m.handle_height, 1.01, 1e-12);
  EXPECT_NEAR(m.handle_inset, 0.1125, 1e-12);
  EXPECT_EQ(m.bottom_min, -10.0);  // no bottom height known: anywhere
  EXPECT_EQ(m.min_fill, LearningOptions{}.default_min_fill);
}

TEST(LandmarkLearning, ObservedExampleTakesTheBestOverlappingRegion) {
  Segmentation seg;
  Region a, b;
  a.box = cv::Rect(0, 0, 100, 200);
  a.mean_hsv = {10.0f, 200.0f, 100.0f};
  a.fill = 0.9f;
  b.box = cv::Rect(90, 0, 100, 200);
  b.mean_hsv = {220.0f, 200.0f, 100.0f};
  b.fill = 0.8f;
  seg.regions = {a, b};
  LabelledExample label;
  label.landmark_class = "door";
  const auto e = observe_example(seg, cv::Rect(85, 0, 100, 200), label);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ((*e->observed_hsv)[0], 220.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(e->fill), 0.8f);
  EXPECT_FALSE(observe_example(seg, cv::Rect(400, 0, 50, 50), label).has_value());
}

}  // namespace landmark_learning_test
}  // namespace comap::master::landmarks
