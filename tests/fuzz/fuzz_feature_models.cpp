// A feature models file (the slave's slave/models/features.yaml) through parse_feature_models.
#include "feature_model.h"
#include "fuzz_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return comap::fuzz::parse_config(data, size, [](const std::string& text) {
    comap::slave::parse_feature_models(text, comap::fuzz::kSource);
  });
}
