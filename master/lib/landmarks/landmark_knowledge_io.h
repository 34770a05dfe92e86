#pragma once
// The landmark knowledge file and the measured-objects file, read with the strict YAML
// reader (common/config/yaml_fields.h: unknown or missing keys are errors naming
// file:line).
//
// Knowledge: `min_visibility` and `classes: [{name, shape, examples, size_mean, size_min,
// size_max, bottom_height, min_fill, handle, colours: [{hsv, achromatic, hue_tolerance,
// saturation, value, count}]}]`, pairs as [low, high] (`handle` [height, inset] or null).
// Measured objects: `objects: [{class, shape, width, height, bottom, colour_rgb}]` with an
// optional `handle: [height, inset]`, examples for landmark_learning.h.
#include <string>
#include <vector>

#include "landmarks/landmark_knowledge.h"
#include "landmarks/landmark_learning.h"

namespace comap::master::landmarks {

std::vector<LabelledExample> parse_measured_objects(const std::string& yaml_text,
                                                    const std::string& source_name);

std::string knowledge_to_yaml(const LandmarkKnowledge& knowledge);
LandmarkKnowledge parse_knowledge(const std::string& yaml_text, const std::string& source_name);
LandmarkKnowledge load_knowledge(const std::string& path);
void save_knowledge(const LandmarkKnowledge& knowledge, const std::string& path);

}  // namespace comap::master::landmarks
