#pragma once
// Writing a world spec as a world file (the schema world_reader.h reads), so that a generated
// world can be stored, inspected and read back by the same strict reader. Materials are
// written once each, by name; numbers with 17 significant digits (doubles round-trip
// exactly), angles in degrees.
#include <string>

#include "world.h"

namespace comap::sim {

// Throws std::invalid_argument when two different materials share a name (the file refers to
// materials by name, so they could not be told apart).
std::string world_yaml(const WorldSpec& spec);
// Writes the file under a temporary name, then renames it; throws std::runtime_error on I/O.
void save_world(const WorldSpec& spec, const std::string& path);

}  // namespace comap::sim
