// A world file (sim/worlds/*.yaml, named by a scenario) through parse_world: the spec, its
// checks and the built world.
#include "fuzz_config.h"
#include "world_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return comap::fuzz::parse_config(data, size, [](const std::string& text) {
    comap::sim::parse_world(text, comap::fuzz::kSource);
  });
}
