#pragma once
// One config file's text through its parser: the only acceptable failure is a
// config::ConfigError that names the file (every message is `file:line:col: ...` or names
// the file and the element). Any other exception escaping, a crash or UB is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "config/yaml_fields.h"

namespace comap::fuzz {

inline constexpr const char* kSource = "fuzz-input.yaml";

template <typename Parse>
int parse_config(const std::uint8_t* data, std::size_t size, Parse&& parse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse(text);
  } catch (const config::ConfigError& e) {
    if (std::string(e.what()).find(kSource) == std::string::npos) {
      std::fprintf(stderr, "config error not naming the file: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}

}  // namespace comap::fuzz
