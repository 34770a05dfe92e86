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
  int tp = 0, fp = 0, truths = 0;
  for (const auto* c : {&door, &ext}) {
    tp += (*c)["true_positives"].get<int>();
    fp += (*c)["false_positives"].get<int>();
    truths += (*c)["truths"].get<int>();
  }
  EXPECT_GE(static_cast<double>(tp) / (tp + fp), 0.8) << j.dump(1);
  EXPECT_GE(static_cast<double>(tp) / truths, 0.5) << j.dump(1);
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
