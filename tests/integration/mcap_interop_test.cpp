// The shipped scan logs open in the reference MCAP reader (@mcap/core, using the summary and
// chunk indexes) and every message decodes with the omgidl schema embedded in the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "integration/process.h"

namespace comap::testing_support {
namespace mcap_interop_test {

namespace fs = std::filesystem;

TEST(McapInterop, ShippedScanLogsDecodeWithTheReferenceReader) {
  const std::string tool = source_path("tests/tools/mcap-check");
  if (!fs::exists(tool + "/node_modules"))
    GTEST_SKIP() << "tests/tools/mcap-check/node_modules is missing (./comap setup installs it)";
  if (!fs::exists("/usr/bin/node") && !fs::exists("/usr/local/bin/node"))
    GTEST_SKIP() << "node is not installed";
  const std::string node =
      fs::exists("/usr/local/bin/node") ? "/usr/local/bin/node" : "/usr/bin/node";
  int logs = 0;
  for (const auto& e : fs::directory_iterator(source_path("sim/logs"))) {
    if (e.path().extension() != ".mcap") continue;
    ++logs;
    const auto [rc, out] = run({node, tool + "/check.mjs", e.path().string()},
                               ::testing::TempDir() + "/mcap-check.json");
    ASSERT_EQ(rc, 0) << out.substr(0, 2000);
    const auto report = nlohmann::json::parse(out.substr(out.find('{')));
    EXPECT_GT(report["messages"].get<int>(), 0);
    EXPECT_EQ(report["decoded_ok"], report["messages"]);
    EXPECT_EQ(report["channels"][0]["topic"], "comap/scan");
    EXPECT_EQ(report["channels"][0]["schema"], "comap::msg::Scan");
    const auto& first = report["channels"][0]["first"];
    EXPECT_EQ(first["image"]["rows"], 120);
    EXPECT_EQ(first["image"]["cols"], 400);
    EXPECT_EQ(first["image"]["ranges_mm"].size(), 48000u);
  }
  EXPECT_EQ(logs, 3);
}

}  // namespace mcap_interop_test
}  // namespace comap::testing_support
