#include "landmarks/landmark_knowledge.h"

#include <gtest/gtest.h>

namespace comap::master::landmarks {
namespace landmark_knowledge_test {

TEST(LandmarkKnowledge, HueDifferenceIsAnAngle) {
  EXPECT_DOUBLE_EQ(hue_difference(10.0, 350.0), 20.0);
  EXPECT_DOUBLE_EQ(hue_difference(350.0, 10.0), 20.0);
  EXPECT_DOUBLE_EQ(hue_difference(0.0, 180.0), 180.0);
  EXPECT_DOUBLE_EQ(hue_difference(5.0, 725.0), 0.0);
}

TEST(LandmarkKnowledge, ColourMatchTakesTheClosestMatchingPrototype) {
  ClassModel m;
  ColourPrototype blue, teal, grey;
  blue.hsv = {220.0f, 200.0f, 150.0f};
  blue.hue_tolerance = 30.0f;
  teal.hsv = {190.0f, 200.0f, 150.0f};
  teal.hue_tolerance = 30.0f;
  grey.hsv = {0.0f, 10.0f, 120.0f};
  grey.achromatic = true;
  grey.s_max = 40.0f;
  m.colours = {blue, teal, grey};
  EXPECT_EQ(m.colour_match({212.0f, 180.0f, 140.0f}), &m.colours[0]);
  EXPECT_EQ(m.colour_match({198.0f, 180.0f, 140.0f}), &m.colours[1]);
  EXPECT_EQ(m.colour_match({90.0f, 20.0f, 60.0f}), &m.colours[2]);  // any hue when grey
  EXPECT_EQ(m.colour_match({90.0f, 180.0f, 140.0f}), nullptr);
  LandmarkKnowledge k;
  k.classes = {m};
  k.classes[0].name = "door";
  EXPECT_EQ(k.find("door"), &k.classes[0]);
  EXPECT_EQ(k.find("window"), nullptr);
  EXPECT_STREQ(to_string(Shape::cylinder), "cylinder");
}

}  // namespace landmark_knowledge_test
}  // namespace comap::master::landmarks
