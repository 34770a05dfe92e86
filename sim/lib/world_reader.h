#pragma once
// Reading a world file (YAML, the schema of sim/worlds/office.yaml) into the model of
// world.h: materials by name, floor and ceiling, walls, furniture, doors, extinguishers and
// decals. Angles in the file are degrees and named `*_deg`; everything else is SI.
#include <string>

#include "world.h"

namespace comap::sim {

// `load_world` reads a file; `parse_world` reads YAML text, naming `source_name` in errors.
// Both throw ConfigError (common/config/yaml_fields.h): unknown keys, missing required keys,
// bad values and unknown material names, each with `file:line:col`, and impossible geometry
// (a decal off any wall) naming the file and the element.
World load_world(const std::string& path);
World parse_world(const std::string& yaml_text, const std::string& source_name);
// The spec alone, checked as far as the file goes (no ray index is built).
WorldSpec parse_world_spec(const std::string& yaml_text, const std::string& source_name);

}  // namespace comap::sim
