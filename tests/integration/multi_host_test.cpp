// The master on one host, a slave and comap-query on another, with each shipped multi-host
// profile: two network namespaces joined by a veth pair stand for the two hosts (no traffic
// leaves the test). The interface and, for unicast, the peer list come from the environment
// variables README.md documents (COMAP_DDS_INTERFACE, COMAP_DDS_PEERS).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "integration/process.h"

namespace comap::testing_support {
namespace multi_host_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::seconds;

const std::string kIp = "/usr/sbin/ip";

// Two namespaces "hosts" A (10.77.0.1) and B (10.77.0.2) joined by a veth pair; removed when
// this goes out of scope.
class TwoHosts {
 public:
  explicit TwoHosts(const std::string& log_dir) : log_(log_dir + "/netns.log") {
    const std::string tag = std::to_string(getpid());
    a_ = "comap-a-" + tag;
    b_ = "comap-b-" + tag;
    veth_a_ = "cva" + tag;
    veth_b_ = "cvb" + tag;
    remove();
    ok_ = ip({"netns", "add", a_}) && ip({"netns", "add", b_}) &&
          ip({"link", "add", veth_a_, "netns", a_, "type", "veth", "peer", "name", veth_b_, "netns",
              b_}) &&
          ip({"-n", a_, "addr", "add", "10.77.0.1/24", "dev", veth_a_}) &&
          ip({"-n", b_, "addr", "add", "10.77.0.2/24", "dev", veth_b_}) &&
          ip({"-n", a_, "link", "set", veth_a_, "up"}) &&
          ip({"-n", b_, "link", "set", veth_b_, "up"}) &&
          ip({"-n", a_, "link", "set", "lo", "up"}) && ip({"-n", b_, "link", "set", "lo", "up"});
  }
  ~TwoHosts() { remove(); }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  // argv run in host A or B with the given environment variables set.
  std::vector<std::string> on(bool host_a, const std::vector<std::string>& env,
                              const std::vector<std::string>& argv) const {
    std::vector<std::string> out = {kIp, "netns", "exec", host_a ? a_ : b_, "/usr/bin/env"};
    out.insert(out.end(), env.begin(), env.end());
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }
  const std::string& veth(bool host_a) const { return host_a ? veth_a_ : veth_b_; }

 private:
  bool ip(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {kIp};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto [rc, out] = run(argv, log_, seconds(10));
    if (rc != 0) error_ = "ip " + args[0] + " " + args[1] + ": " + out;
    return rc == 0;
  }
  void remove() {
    for (const auto& ns : {a_, b_}) run({kIp, "netns", "del", ns}, log_, seconds(10));
  }

  std::string log_;
  std::string a_, b_, veth_a_, veth_b_;
  bool ok_ = false;
  std::string error_;
};

// Master in A, slave rosi-1 replaying its log and then comap-query in B, all on `profile`
// with COMAP_DDS_INTERFACE set to their host's veth and `env`.
void run_across_hosts(const std::string& profile_name, const std::vector<std::string>& env) {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("comap-multihost-" + std::to_string(getpid()) + "-" + profile_name);
  fs::remove_all(dir);
  fs::create_directories(dir);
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
