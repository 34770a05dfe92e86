// A measured-objects file (the labelled examples comap-sim learn reads) through
// parse_measured_objects.
#include "fuzz_config.h"
#include "landmarks/landmark_knowledge_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return comap::fuzz::parse_config(data, size, [](const std::string& text) {
    comap::master::landmarks::parse_measured_objects(text, comap::fuzz::kSource);
  });
}
