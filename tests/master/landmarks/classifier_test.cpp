#include "landmarks/classifier.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "measured_objects.h"

namespace comap::master::landmarks {
namespace {

TEST(ClassifierLearning, MeasuredObjectsGiveSizeColourAndHandleModels) {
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

TEST(ClassifierLearning, ObservedColoursClusterByHueAndSaturation) {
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

TEST(ClassifierKnowledge, YamlRoundTripAndStrictKeys) {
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

TEST(ClassifierKnowledge, MeasuredObjectErrorsNameTheLine) {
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

TEST(ClassifierKnowledge, ShippedKnowledgeLoads) {
  const auto k = load_knowledge(COMAP_SOURCE_ROOT "/master/models/landmarks.yaml");
  const ClassModel* door = k.find("door");
  const ClassModel* ext = k.find("fire_extinguisher");
  ASSERT_TRUE(door && ext);
  EXPECT_TRUE(door->handle);
  EXPECT_GE(door->colours.size(), 5u);  // red, blue, green, yellow, grey doors
  EXPECT_NEAR(ext->size_mean.x(), 0.16, 0.03);
  EXPECT_GT(k.min_visibility, 0.7);
}

// A candidate as the extractor would measure it: an upright face `w` x `h` metres standing
// at `bottom`, 3 m ahead, seen whole in both images.
Candidate candidate(double w, double h, double bottom, cv::Vec3f hsv, float fill = 0.95f) {
  Candidate c;
  c.mean_hsv = hsv;
  c.fill = fill;
  c.stereo.ok = true;
  c.stereo.match_score = 0.95;
  c.stereo.right_inside = 1.0;
  c.stereo.rms = 0.1;
  c.stereo.sides = 2;
  for (Measurement* m : {&c.planar, &c.upright}) {
    m->size = {w, h};
    m->bottom_height = bottom;
    m->top_height = bottom + h;
    m->centre_camera = {0, 0, 3};
    m->normal_camera = {0, 0, -1};
    m->view_angle = 0.0;
    m->normal_world_z = 0.0;
  }
  return c;
}

TEST(Classifier, AcceptsADoorAndAnExtinguisherRejectsAWideRectangleAndABin) {
  const LandmarkKnowledge k = testing::measured_knowledge();
  const cv::Vec3f blue(223.0f, 210.0f, 160.0f), red(0.0f, 225.0f, 170.0f);
  EXPECT_EQ(classify(candidate(0.9, 2.05, 0.0, blue), k).landmark_class, "door");
  EXPECT_EQ(classify(candidate(0.16, 0.55, 0.3, red, 0.85f), k).landmark_class,
            "fire_extinguisher");
  // A wide rectangle of a door's colour: too wide for a door.
  const auto wide = classify(candidate(2.0, 2.05, 0.0, blue), k);
  EXPECT_TRUE(wide.landmark_class.empty());
  EXPECT_NE(wide.reason.find("door: too large"), std::string::npos) << wide.reason;
  // A red bin: short and wide, on the floor: neither a door nor an extinguisher.
  const auto bin = classify(candidate(0.34, 0.45, 0.0, red, 0.85f), k);
  EXPECT_TRUE(bin.landmark_class.empty()) << bin.landmark_class;
  EXPECT_NE(bin.reason.find("fire_extinguisher: too large"), std::string::npos) << bin.reason;
  // A poster of a door's colour hung at eye height: too small (seen whole, unclipped).
  EXPECT_TRUE(classify(candidate(0.6, 0.85, 1.0, blue), k).landmark_class.empty());
  // A door lying flat (a table top of a door's colour) is not upright.
  Candidate flat = candidate(0.9, 2.05, 0.0, blue);
  flat.planar.normal_world_z = 0.9;
  EXPECT_NE(classify(flat, k).reason.find("not upright"), std::string::npos);
  // Less than three quarters seen: the door cut by the image's left edge to 60 %.
  Candidate cut = candidate(0.5, 2.05, 0.0, blue);
  cut.clipped_left = true;
  EXPECT_NE(classify(cut, k).reason.find("door: visibility"), std::string::npos);
  // A door whose bottom is hidden still counts when its top stands at a door's height.
  Candidate hidden = candidate(0.9, 1.6, 0.45, blue);
  hidden.occluded_bottom = true;
  EXPECT_EQ(classify(hidden, k).landmark_class, "door");
}

}  // namespace
}  // namespace comap::master::landmarks
