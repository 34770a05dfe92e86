// A fleet file (comap-master --fleet) through master::parse_fleet_config.
#include "fleet_config.h"
#include "fuzz_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return comap::fuzz::parse_config(data, size, [](const std::string& text) {
    comap::master::parse_fleet_config(text, comap::fuzz::kSource);
  });
}
