// Every shipped Cyclone profile and fleet config loads. Each profile is tried inside a
// network namespace of its own (only loopback), so no discovery traffic leaves the test.
#include <gtest/gtest.h>

#include <filesystem>

#include "integration/process.h"

namespace comap::testing_support {
namespace deployments_test {

namespace fs = std::filesystem;

bool can_make_network_namespace() {
  const auto [rc, out] =
      run({"/usr/bin/unshare", "-n", "/bin/true"}, ::testing::TempDir() + "/unshare-probe.log");
  return rc == 0;
}

std::vector<std::string> shipped(const std::string& folder, const std::string& ext) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(source_path(folder)))
    if (e.path().extension() == ext) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Deployments, EveryShippedProfileAndFleetConfigLoads) {
  if (!can_make_network_namespace())
    GTEST_SKIP() << "unshare -n is not permitted here: the profiles cannot be tried in an "
                    "isolated network namespace";
  const auto profiles = shipped("deployments/cyclone", ".xml");
  const auto fleets = shipped("deployments/fleets", ".yaml");
  ASSERT_GE(profiles.size(), 3u);
  ASSERT_GE(fleets.size(), 1u);
  for (const auto& profile : profiles) {
    for (const auto& fleet : fleets) {
      const std::string script = "ip link set lo up && exec " + bin("comap-master") +
                                 " --check-config --domain 7 --dds-profile " + profile +
                                 " --fleet " + fleet;
      const auto [rc, out] = run({"/usr/bin/unshare", "-n", "/bin/sh", "-c", script},
                                 ::testing::TempDir() + "/deploy-check.log");
      EXPECT_EQ(rc, 0) << profile << " + " << fleet << ":\n" << out;
      EXPECT_NE(out.find("\"ok\": true"), std::string::npos) << out;
    }
  }
}

TEST(Deployments, ABrokenProfileIsRefusedWithCyclonesReason) {
  const std::string bad = ::testing::TempDir() + "/broken-profile.xml";
  std::ofstream(bad) << "<CycloneDDS><Domain id=\"any\"><General><NoSuchThing/></General>"
                        "</Domain></CycloneDDS>";
  const auto [rc, out] =
      run({bin("comap-master"), "--check-config", "--domain", "7", "--dds-profile", bad},
          ::testing::TempDir() + "/deploy-bad.log");
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("profile"), std::string::npos) << out;
}

}  // namespace deployments_test
}  // namespace comap::testing_support
