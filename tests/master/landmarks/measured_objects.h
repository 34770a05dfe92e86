#pragma once
// A tape-measure knowledge for the drawn test scenes: the doors and extinguishers the tests
// draw, learned through parse_measured_objects / learn_from_examples.
#include "landmarks/landmark_knowledge_io.h"
#include "landmarks/landmark_learning.h"

namespace comap::master::landmarks::testing {

inline const char* kMeasuredObjects = R"(objects:
  - {class: door, shape: rectangle, width: 0.9, height: 2.05, bottom: 0.0,
     colour_rgb: [30, 70, 170], handle: [1.05, 0.12]}
  - {class: door, shape: rectangle, width: 1.0, height: 2.1, bottom: 0.0,
     colour_rgb: [180, 30, 35], handle: [1.05, 0.12]}
  - {class: fire_extinguisher, shape: cylinder, width: 0.16, height: 0.55, bottom: 0.3,
     colour_rgb: [200, 20, 20]}
  - {class: fire_extinguisher, shape: cylinder, width: 0.18, height: 0.6, bottom: 0.0,
     colour_rgb: [200, 20, 20]}
)";

inline LandmarkKnowledge measured_knowledge() {
  return learn_from_examples(parse_measured_objects(kMeasuredObjects, "measured.yaml"));
}

}  // namespace comap::master::landmarks::testing
