// The master on one host, a slave and comap-query on another, with each shipped multi-host
// profile: two network namespaces joined by a veth pair stand for the two hosts (no traffic
// leaves the test; integration/netns.h). The interface and, for unicast, the peer list come
// from the environment variables README.md documents (COMAP_DDS_INTERFACE, COMAP_DDS_PEERS).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "integration/netns.h"
#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace multi_host_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::seconds;

// Master in A, slave rosi-1 replaying its log and then comap-query in B, all on `profile`
// with COMAP_DDS_INTERFACE set to their host's veth and `env`.
void run_across_hosts(const std::string& profile_name, const std::vector<std::string>& env) {
  const testing_support::ScratchDir scratch("multihost-" + profile_name);  // kept if it failed
  const fs::path& dir = scratch.path();
  TwoHosts hosts(dir.string());
  if (!hosts.ok())
    GTEST_SKIP() << "network namespaces cannot be made here (needs root and ip netns): "
                 << hosts.error();
  const auto env_of = [&](bool host_a) {
    std::vector<std::string> out = {"COMAP_DDS_INTERFACE=" + hosts.veth(host_a)};
    out.insert(out.end(), env.begin(), env.end());
    return out;
  };
  std::ofstream(dir / "fleet.yaml") << "fleet: t\nrobots:\n  - id: rosi-1\n";
  const std::string profile = source_path("deployments/cyclone/" + profile_name);
  const std::vector<std::string> domain = {"--domain", "17", "--dds-profile", profile};
  const auto with = [&](std::vector<std::string> argv) {  // domain flags before a subcommand
    argv.insert(argv.begin() + 1, domain.begin(), domain.end());
    return argv;
  };
  ChildProcess master(
      hosts.on(true, env_of(true),
               with({bin("comap-master"), "--store", (dir / "m.db").string(), "--fleet",
                     (dir / "fleet.yaml").string(), "--no-registration"})),
      (dir / "master.log").string());
  ASSERT_TRUE(master.wait_for_output("listening on domain", seconds(15))) << master.output();
  const auto start = std::chrono::steady_clock::now();
  const auto [slave_rc, slave_out] =
      run(hosts.on(
              false, env_of(false),
              with({bin("comap-slave"), "--id", "rosi-1", "--replay",
                    source_path("sim/logs/rosi-1.mcap"), "--exit-when-done", "--report",
                    (dir / "rosi-1.json").string(), "--outbox", (dir / "rosi-1.outbox").string()})),
          (dir / "slave.log").string(), seconds(25));
  ASSERT_EQ(slave_rc, 0) << slave_out << "\n--- master ---\n" << master.output();
  const json report = json::parse(std::ifstream(dir / "rosi-1.json"));
  const auto [query_rc, query_out] =
      run(hosts.on(false, env_of(false),
                   with({bin("comap-query"), "--timeout", "10", "--settled", "stats"})),
          (dir / "query.log").string(), seconds(20));
  ASSERT_EQ(query_rc, 0) << query_out << "\n--- master ---\n" << master.output();
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const json stats = json::parse(query_out.substr(query_out.find('{')));
  EXPECT_GT(report["stored"].get<int>(), 0) << report;
  EXPECT_EQ(report["pending"], 0) << report;
  EXPECT_EQ(report["rejected"], 0) << report;
  EXPECT_EQ(stats["scans"], report["stored"]) << stats.dump();
  std::printf("[ measured ] %s across two hosts: %d scans stored, stats answered; %.1f s\n",
              profile_name.c_str(), stats["scans"].get<int>(), took);
  master.signal(SIGINT);
  EXPECT_EQ(master.wait_for(seconds(15)), std::optional<int>(0)) << master.output();
}

TEST(MultiHost, LanProfileWithMulticastDiscoveryOnTheChosenInterface) {
  run_across_hosts("lan.xml", {});
}

TEST(MultiHost, UnicastProfileWithAPeerListAndTheChosenInterface) {
  // Both hosts listed everywhere (a host may list itself), plus two that do not answer.
  run_across_hosts("unicast.xml", {"COMAP_DDS_PEERS=10.77.0.1 10.77.0.2 10.77.0.3 10.77.0.4"});
}

}  // namespace multi_host_test
}  // namespace comap::testing_support
