// The evaluation on the simulated stereo camera of the office world (a small run).
#include "landmark_evaluation.h"

#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

#include "landmarks/landmark_knowledge_io.h"
#include "world_reader.h"

namespace comap::sim {
namespace landmark_evaluation_test {

using master::landmarks::ClassModel;
using master::landmarks::LandmarkKnowledge;
using master::landmarks::load_knowledge;

const char* kWorld = COMAP_SOURCE_ROOT "/sim/worlds/office.yaml";
const char* kKnowledge = COMAP_SOURCE_ROOT "/master/models/landmarks.yaml";

TEST(LandmarkEvaluation, SmallSimRunMeetsSaneBounds) {
  const World world = load_world(kWorld);
  const LandmarkKnowledge knowledge = load_knowledge(kKnowledge);
  EvaluationOptions o;
  o.frames = 8;
  o.seed = 3;
  const nlohmann::json j = evaluate_landmarks(world, o, &knowledge);
  EXPECT_EQ(j["frames"], 8);
  EXPECT_EQ(j["day_frames"], 4);
  EXPECT_EQ(j["night_frames"], 4);
  const auto& door = j["classes"]["door"];
  const auto& ext = j["classes"]["fire_extinguisher"];
  ASSERT_GT(door["truths"].get<int>() + ext["truths"].get<int>(), 4);
  // Each class on its own: a pooled figure would pass with one class never found.
  for (const auto* c : {&door, &ext}) {
    ASSERT_GT((*c)["truths"].get<int>(), 0) << j.dump(1);
    EXPECT_GE((*c)["precision"].get<double>(), 0.8) << j.dump(1);
    EXPECT_GE((*c)["recall"].get<double>(), 0.5) << j.dump(1);
  }
  for (const auto* c : {&door, &ext}) {
    if ((*c)["centre_error_m"]["count"].get<int>() > 0) {
      EXPECT_LT((*c)["centre_error_m"]["median"].get<double>(), 0.1) << j.dump(1);
    }
  }
  for (const char* stage :
       {"preprocess", "dense_stereo", "regions", "classify", "corners", "extraction", "pipeline"}) {
    ASSERT_TRUE(j["stages"].contains(stage)) << stage;
    EXPECT_GT(j["stages"][stage]["mean_ms"].get<double>(), 0.0) << stage;
  }
  for (const char* m : {"sojka", "shi_tomasi", "harris"})
    EXPECT_TRUE(j["corner_error_px"].contains(m));
  EXPECT_TRUE(j["missed_detail"].is_array());
}

TEST(LandmarkEvaluation, SeedRangesParseAndOverlappingOnesAreRefused) {
  const SeedRange r = parse_seed_range("10-19", "--world-seeds");
  EXPECT_EQ(r.first, 10u);
  EXPECT_EQ(r.last, 19u);
  EXPECT_EQ(r.size(), 10u);
  EXPECT_EQ(parse_seed_range("7", "x").size(), 1u);
  for (const char* bad : {"", "a", "5-3", "1-", "-2", "1-2-3"})
    EXPECT_THROW(parse_seed_range(bad, "--world-seeds"), std::invalid_argument) << bad;
  WorldsEvaluationOptions o;
  o.score = {10, 19};
  o.learn = SeedRange{19, 25};
  try {
    evaluate_on_generated_worlds(o);
    FAIL() << "overlapping ranges accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
  o.learn.reset();
  EXPECT_THROW(evaluate_on_generated_worlds(o), std::invalid_argument);  // nothing to know
}

TEST(LandmarkEvaluation, GeneratedWorldReportsEachClassAndLandmarkFreeFrames) {
  const LandmarkKnowledge knowledge = load_knowledge(kKnowledge);
  WorldsEvaluationOptions o;
  o.score = {1001, 1001};
  o.per_world.frames = 6;
  o.per_world.free_frames = 3;
  o.per_world.pose_error = {2.0, 0.1};
  const nlohmann::json j = evaluate_on_generated_worlds(o, &knowledge);
  EXPECT_EQ(j["scoring_worlds"], "1001");
  EXPECT_TRUE(j["learning_worlds"].is_null());
  EXPECT_EQ(j["pose_error"]["pitch_deg"], 2.0);
  ASSERT_EQ(j["worlds"].size(), 1u);
  EXPECT_EQ(j["worlds"][0]["frames"], 6);
  EXPECT_EQ(j["pooled"]["landmark_free_frames"], 3);
  for (const char* c : {"door", "fire_extinguisher"}) {
    const auto& s = j["summary"][c];
    for (const char* key : {"precision", "recall", "recall_2_8m", "centre_error_median_m",
                            "false_positives_per_landmark_free_frame", "truths"})
      EXPECT_TRUE(s.contains(key)) << c << " " << key;
    EXPECT_TRUE(s["false_positives_per_landmark_free_frame"].is_number()) << c;
    // Every false positive is told by what the world has under it, survey and free apart.
    const auto& pc = j["pooled"]["classes"][c];
    const auto total = [](const nlohmann::json& tally) {
      int n = 0;
      for (const auto& [surface, count] : tally.items()) n += count.get<int>();
      return n;
    };
    EXPECT_EQ(total(pc["false_positive_surfaces"]), pc["false_positives"].get<int>()) << c;
    EXPECT_EQ(total(pc["false_positive_surfaces_landmark_free"]),
              pc["false_positives_landmark_free"].get<int>())
        << c;
    EXPECT_EQ(total(pc["missed_at"]), pc["missed"].get<int>()) << c;
  }
  EXPECT_TRUE(j["families"].contains(j["worlds"][0]["layout"].get<std::string>()));
  EXPECT_EQ(j["worst_world"]["world_seed"], 1001);
}

// The shipped knowledge is what `comap-sim learn --world-seeds 100-105 --frames 24` learns
// (tuning worlds; scores are taken on worlds 1000 and up).
TEST(LandmarkEvaluation, ShippedKnowledgeIsRelearnedFromItsTuningWorlds) {
  const LandmarkKnowledge shipped = load_knowledge(kKnowledge);
  int used = 0;
  const LandmarkKnowledge k =
      learn_from_generated_worlds({100, 105}, 24, SimLearningOptions{}, &used);
  ASSERT_EQ(k.classes.size(), shipped.classes.size());
  for (std::size_t i = 0; i < k.classes.size(); ++i) {
    const ClassModel &a = k.classes[i], &b = shipped.classes[i];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.examples, b.examples);
    EXPECT_EQ(a.any_colour, b.any_colour);
    EXPECT_EQ(a.handle, b.handle);
    EXPECT_LT((a.size_min - b.size_min).cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_LT((a.size_max - b.size_max).cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_NEAR(a.bottom_min, b.bottom_min, 1e-3);
    EXPECT_NEAR(a.bottom_max, b.bottom_max, 1e-3);
    EXPECT_NEAR(a.min_fill, b.min_fill, 1e-3);
    ASSERT_EQ(a.colours.size(), b.colours.size());
    for (std::size_t c = 0; c < a.colours.size(); ++c) {
      EXPECT_NEAR(a.colours[c].hsv[0], b.colours[c].hsv[0], 0.01);
      EXPECT_NEAR(a.colours[c].hue_tolerance, b.colours[c].hue_tolerance, 0.01);
    }
  }
}

TEST(LandmarkEvaluation, LearningOnSimFramesGivesBothClasses) {
  const World world = load_world(kWorld);
  SimLearningOptions o;
  o.frames = 12;
  int used = 0;
  const LandmarkKnowledge k = learn_from_sim(world, o, &used);
  EXPECT_GT(used, 5);
  const ClassModel* door = k.find("door");
  const ClassModel* ext = k.find("fire_extinguisher");
  ASSERT_TRUE(door && ext);
  EXPECT_TRUE(door->handle);
  EXPECT_NEAR(door->size_mean.y(), 2.06, 0.05);
  EXPECT_NEAR(ext->size_mean.y(), 0.56, 0.05);
  EXPECT_FALSE(door->colours.empty());
}

}  // namespace landmark_evaluation_test
}  // namespace comap::sim
