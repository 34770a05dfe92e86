// Feature models: the shipped file loads and covers the sim office's doors and
// extinguishers; strict parsing names the file and line; the colour space shrugs off light.
#include "feature_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "config/yaml_fields.h"
#include "world.h"
#include "world_reader.h"

namespace comap::slave {
namespace feature_model_test {

using ::testing::HasSubstr;

const std::string kShipped = std::string(COMAP_SOURCE_ROOT) + "/slave/models/features.yaml";

const std::string kOneModel = R"(models:
  - name: door-x
    class: door
    size: [0.9, 2.0]
    colour: [10, 200, 30]
)";

std::string error_of(const std::string& yaml) {
  try {
    parse_feature_models(yaml, "bad.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::string with_line(const std::string& line) { return kOneModel + "    " + line + "\n"; }

TEST(FeatureModels, ShippedFileLoads) {
  const std::vector<FeatureModel> models = load_feature_models(kShipped);
  ASSERT_FALSE(models.empty());
  int doors = 0, extinguishers = 0;
  for (const FeatureModel& m : models) {
    doors += m.feature_class == "door";
    extinguishers += m.feature_class == "fire_extinguisher";
    EXPECT_GT(m.size.x(), 0.0);
    EXPECT_LT(m.min_distance, m.max_distance);
    if (m.feature_class == "door") {
      EXPECT_NEAR(m.min_distance, 2.0, 0.15) << m.name;
      EXPECT_NEAR(m.max_distance, 8.0, 0.15) << m.name;
      EXPECT_TRUE(m.upright);
      EXPECT_TRUE(m.flush);
    }
  }
  EXPECT_GE(doors, 5);
  EXPECT_EQ(extinguishers, 1);
}

TEST(FeatureModels, ShippedModelsCoverTheOfficeDoorsAndExtinguishers) {
  const sim::World office =
      sim::load_world(std::string(COMAP_SOURCE_ROOT) + "/sim/worlds/office.yaml");
  const std::vector<FeatureModel> models = load_feature_models(kShipped);
  auto matching = [&](const std::string& cls, const sim::Rgb& c, double w, double h) {
    const RobustColour colour = robust_colour(c.r, c.g, c.b);
    for (const FeatureModel& m : models)
      if (m.feature_class == cls && m.colour_matches(colour) &&
          std::abs(w - m.size.x()) <= m.size_tolerance.x() / 2 &&
          std::abs(h - m.size.y()) <= m.size_tolerance.y() / 2)
        return true;
    return false;
  };
  for (const sim::Door& d : office.spec().doors)
    EXPECT_TRUE(matching("door", d.leaf.colour, d.width, d.height)) << d.name;
  for (const sim::Extinguisher& x : office.spec().extinguishers)
    EXPECT_TRUE(matching("fire_extinguisher", x.material.colour, 2 * x.radius, x.height)) << x.name;
  // A chromatic door's frame is not a door of its colour. (The grey door's colour is neutral
  // like its dark frame and the walls under any light: that model relies on the geometry.)
  for (const sim::Door& d : office.spec().doors) {
    const sim::Rgb l = d.leaf.colour, f = d.frame.colour;
    const RobustColour leaf = robust_colour(l.r, l.g, l.b), frame = robust_colour(f.r, f.g, f.b);
    if (chroma_distance(leaf, robust_colour(128, 128, 128)) < 0.05f) continue;
    for (const FeatureModel& m : models)
      if (m.colour_matches(leaf)) {
        EXPECT_FALSE(m.colour_matches(frame)) << d.name << " frame vs " << m.name;
      }
  }
}

TEST(FeatureModels, DefaultsFillOptionalKeys) {
  const std::vector<FeatureModel> models = parse_feature_models(kOneModel, "one.yaml");
  ASSERT_EQ(models.size(), 1u);
  const FeatureModel& m = models[0];
  EXPECT_EQ(m.name, "door-x");
  EXPECT_EQ(m.feature_class, "door");
  EXPECT_TRUE(m.size.isApprox(Eigen::Vector2d(0.9, 2.0)));
  EXPECT_EQ(m.colour, (std::array<std::uint8_t, 3>{10, 200, 30}));
  EXPECT_DOUBLE_EQ(m.min_distance, 2.0);
  EXPECT_DOUBLE_EQ(m.max_distance, 8.0);
  EXPECT_TRUE(m.upright);
  EXPECT_FALSE(m.flush);
  EXPECT_TRUE(parse_feature_models(with_line("flush: true"), "x")[0].flush);
  const FeatureModel flat =
      parse_feature_models(with_line("upright: false") + "    distance: [0.5, 3]\n", "x")[0];
  EXPECT_FALSE(flat.upright);
  EXPECT_DOUBLE_EQ(flat.min_distance, 0.5);
  EXPECT_DOUBLE_EQ(flat.max_distance, 3.0);
}

TEST(FeatureModels, ErrorsNameTheFileAndLine) {
  EXPECT_THAT(error_of(with_line("colr: [1, 2, 3]")),
              HasSubstr("bad.yaml:6:5: model door-x: unknown key 'colr'"));
  EXPECT_THAT(error_of("models:\n  - {name: a, class: door, colour: [1, 2, 3], sise: [1, 2]}\n"),
              HasSubstr("bad.yaml:2:"));
  EXPECT_THAT(error_of("models:\n  - {name: a, class: door, colour: [1, 2, 3], sise: [1, 2]}\n"),
              HasSubstr("is key 'sise' a misspelling?"));
  EXPECT_THAT(error_of(kOneModel + "extra: 1\n"),
              HasSubstr("bad.yaml:6:1: feature models: unknown key 'extra'"));
  EXPECT_THAT(error_of("models: [\n"), HasSubstr("YAML syntax error"));
  EXPECT_THAT(error_of("models: []\n"), HasSubstr("the list is empty"));
  EXPECT_THAT(error_of("nothing: 1\n"), HasSubstr("missing required key 'models'"));
}

TEST(FeatureModels, BadValuesAreRejected) {
  EXPECT_THAT(error_of(with_line("size_tolerance: [1.0, 0.1]")), HasSubstr("below the size"));
  EXPECT_THAT(error_of(with_line("distance: [8, 2]")), HasSubstr("0 <= min < max"));
  EXPECT_THAT(error_of(with_line("upright: maybe")), HasSubstr("true or false"));
  EXPECT_THAT(error_of(with_line("flush: [1]")), HasSubstr("key 'flush' must be true or false"));
  EXPECT_THAT(error_of(with_line("ratio_threshold: -1")), HasSubstr("must be > 0"));
  EXPECT_THAT(error_of(with_line("chroma_tolerance: x")), HasSubstr("must be a number"));
  std::string yaml = kOneModel;
  yaml.replace(yaml.find("[10, 200, 30]"), 13, "[10, 300, 30]");
  EXPECT_THAT(error_of(yaml), HasSubstr("bad.yaml:5:13: model door-x: key 'colour' must be"));
  yaml = kOneModel;
  yaml.replace(yaml.find("[0.9, 2.0]"), 10, "[0.9, -2.0]");
  EXPECT_THAT(error_of(yaml), HasSubstr("two positive numbers"));
  EXPECT_THAT(error_of(kOneModel + kOneModel.substr(8)),
              HasSubstr("bad.yaml:6:11: model door-x: duplicate model name 'door-x'"));
}

TEST(FeatureModels, ColourSpaceIsRobustToLight) {
  FeatureModel red;
  red.colour = {180, 30, 35};
  // Half or one and a half times the light: still the model's colour.
  EXPECT_TRUE(red.colour_matches(robust_colour(90, 15, 17)));
  EXPECT_TRUE(red.colour_matches(robust_colour(255, 45, 52)));
  // Much darker, or another hue, is not.
  EXPECT_FALSE(red.colour_matches(robust_colour(36, 6, 7)));
  EXPECT_FALSE(red.colour_matches(robust_colour(180, 80, 35)));
  EXPECT_FALSE(red.colour_matches(robust_colour(240, 240, 240)));
  const RobustColour a = robust_colour(100, 50, 25), b = robust_colour(200, 100, 50);
  EXPECT_LT(chroma_distance(a, b), 0.01f);
  EXPECT_NEAR(brightness_log_ratio(a, b), std::log(2.0), 1e-5);
}

}  // namespace feature_model_test
}  // namespace comap::slave
