#include "config/yaml_fields.h"

#include <gtest/gtest.h>

#include <string>

namespace comap::config {
namespace yaml_fields_test {

// The error reading `key` from `yaml`, or "" when it was read.
std::string error_reading(const std::string& yaml, const char* key) {
  try {
    Fields f(parse_yaml(yaml, "t.yaml"), "t.yaml", "options");
    if (std::string(key) == "list") {
      f.numbers(key, 3);
    } else {
      f.number(key);
    }
    return "";
  } catch (const ConfigError& e) {
    return e.what();
  }
}

// One case per spelling of a non-finite number YAML knows, and one beyond float's range:
// each is refused with the key and the line named.
TEST(YamlFields, EveryNonFiniteNumberIsRefusedNamingTheKey) {
  for (const char* bad : {".nan", ".NaN", ".inf", "-.inf", "+.Inf", "1e39", "-1e300"}) {
    const std::string e = error_reading(std::string("edge_factor: ") + bad + "\n", "edge_factor");
    EXPECT_NE(e.find("t.yaml:1:"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("'edge_factor'"), std::string::npos) << bad << ": " << e;
  }
  EXPECT_EQ(error_reading("edge_factor: 3.5\n", "edge_factor"), "");
}

TEST(YamlFields, ANonFiniteNumberInAListIsRefusedNamingTheKey) {
  const std::string e = error_reading("list: [1, .nan, 3]\n", "list");
  EXPECT_NE(e.find("'list' must be finite"), std::string::npos) << e;
}

}  // namespace yaml_fields_test
}  // namespace comap::config
