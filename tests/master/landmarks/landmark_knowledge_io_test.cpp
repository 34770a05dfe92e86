#include "landmarks/landmark_knowledge_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "measured_objects.h"

namespace comap::master::landmarks {
namespace landmark_knowledge_io_test {

TEST(LandmarkKnowledgeIo, YamlRoundTripAndStrictKeys) {
  const LandmarkKnowledge k = testing::measured_knowledge();
  const std::string text = knowledge_to_yaml(k);
  const LandmarkKnowledge back = parse_knowledge(text, "k.yaml");
  ASSERT_EQ(back.classes.size(), k.classes.size());
  for (std::size_t i = 0; i < k.classes.size(); ++i) {
    const auto& a = k.classes[i];
    const auto& b = back.classes[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.shape, b.shape);
    EXPECT_EQ(a.handle, b.handle);
    EXPECT_NEAR(a.size_max.y(), b.size_max.y(), 1e-4);
    ASSERT_EQ(a.colours.size(), b.colours.size());
    EXPECT_NEAR(a.colours[0].hsv[0], b.colours[0].hsv[0], 1e-3);
    EXPECT_EQ(a.colours[0].achromatic, b.colours[0].achromatic);
  }
  auto expect_error = [](const std::string& yaml, const std::string& fragment) {
    try {
      parse_knowledge(yaml, "k.yaml");
      FAIL() << "accepted: " << yaml;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("k.yaml:"), std::string::npos) << e.what();
    }
  };
  std::string unknown = text;
  unknown.replace(unknown.find("min_fill"), 8, "min_filll");
  expect_error(unknown, "min_fil");
  expect_error("min_visibility: 0.75\nclasses: []\ncolour: red\n", "unknown key 'colour'");
  expect_error("classes: []\n", "min_visibility");
  expect_error("min_visibility: 2\nclasses: []\n", "min_visibility");

  const auto path = std::filesystem::temp_directory_path() / "comap_landmark_knowledge.yaml";
  save_knowledge(k, path.string());
  EXPECT_EQ(load_knowledge(path.string()).classes.size(), 2u);
  std::filesystem::remove(path);
  EXPECT_THROW(load_knowledge("/nonexistent/k.yaml"), std::exception);
}

TEST(LandmarkKnowledgeIo, AnyColourRoundTripsAndMatchesEveryColour) {
  LandmarkKnowledge k = testing::measured_knowledge();
  ASSERT_FALSE(k.classes.empty());
  k.classes[0].any_colour = true;
  k.classes[0].colours.clear();
  const std::string text = knowledge_to_yaml(k);
  EXPECT_NE(text.find("colours: any"), std::string::npos) << text;
  const LandmarkKnowledge back = parse_knowledge(text, "k.yaml");
  ASSERT_TRUE(back.classes[0].any_colour);
  for (const cv::Vec3f& hsv :
       {cv::Vec3f(0, 0, 10), cv::Vec3f(200, 250, 90), cv::Vec3f(40, 30, 250)})
    EXPECT_NE(back.classes[0].colour_match(hsv), nullptr);
  for (std::size_t i = 1; i < back.classes.size(); ++i) EXPECT_FALSE(back.classes[i].any_colour);
}

TEST(LandmarkKnowledgeIo, MeasuredObjectErrorsNameTheLine) {
  try {
    parse_measured_objects(
        "objects:\n  - {class: door, shape: oval, width: 1, height: 2, bottom: 0, "
        "colour_rgb: [1, 2, 3]}\n",
        "m.yaml");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rectangle"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_measured_objects("objects:\n  - {class: door}\n", "m.yaml"), std::exception);
}

TEST(LandmarkKnowledgeIo, ShippedKnowledgeLoads) {
  const auto k = load_knowledge(COMAP_SOURCE_ROOT "/master/models/landmarks.yaml");
  const ClassModel* door = k.find("door");
  const ClassModel* ext = k.find("fire_extinguisher");
  ASSERT_TRUE(door && ext);
  // Learned across buildings: a door is told by its geometry, not its paint or its handle's
  // place; an extinguisher is red (EN 3) and of the sizes sold.
  EXPECT_TRUE(door->any_colour);
  EXPECT_FALSE(door->handle);
  EXPECT_LE(door->size_min.x(), 0.78);
  EXPECT_GE(door->size_max.x(), 1.2);
  EXPECT_LE(door->size_min.y(), 1.96);
  EXPECT_GE(door->size_max.y(), 2.2);
  EXPECT_FALSE(ext->any_colour);
  EXPECT_FALSE(ext->colours.empty());
  EXPECT_LE(ext->bottom_min, 0.0);
  EXPECT_GE(ext->bottom_max, 1.1);  // hung at up to 1.2 m
  EXPECT_GT(k.min_visibility, 0.7);
}

}  // namespace landmark_knowledge_io_test
}  // namespace comap::master::landmarks
