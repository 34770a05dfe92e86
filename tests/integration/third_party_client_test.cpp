// The wire contract is enough for a third party: a slave written in plain C from
// docs/wire-contract.md and idl/*.idl alone (tests/third_party_client/robot_client.c) is built
// here from nothing but that source, the C types idlc makes of the IDL, and Cyclone DDS, and
// then does a slave's job against a real comap-master: heartbeats, N scans stored and fused,
// each acknowledged, and one invalid scan rejected with the reason the document names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace third_party_client_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::seconds;

constexpr int kScans = 6;
const char* const kRobot = "outsider-7";
// The client's room (robot_client.c): the box [0, 8] x [0, 6] x [0, 3] m in the world frame.
constexpr double kRoom[3] = {8.0, 6.0, 3.0};

// key=value lines the build writes next to the binaries (tests/third_party_client/CMakeLists.txt).
std::map<std::string, std::string> toolchain() {
  std::map<std::string, std::string> out;
  std::ifstream in(bin("third-party-client-toolchain.txt"));
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return out;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last line of the client's output that is a JSON object: its summary.
json summary_of(const std::string& out) {
  std::istringstream lines(out);
  std::string line, last;
  while (std::getline(lines, line))
    if (!line.empty() && line.front() == '{') last = line;
  return last.empty() ? json() : json::parse(last);
}

class ThirdPartyClient : public ::testing::Test {
 protected:
  // Builds the client once, in a directory holding only its source and idlc's output: no
  // comap include path, no comap library, no CMake.
  static void SetUpTestSuite() {
    scratch_ =
        new testing_support::ScratchDir("third-party", testing_support::ScratchDir::Owner::kSuite);
    dir_ = new fs::path(scratch_->path());
    fs::create_directories(*dir_ / "types");
    fs::copy_file(source_path("tests/third_party_client/robot_client.c"), *dir_ / "robot_client.c");
    const auto tools = toolchain();
    for (const char* key : {"cc", "idlc", "dds_include", "dds_library", "readelf"})
      if (!tools.count(key) || tools.at(key).empty()) {
        *build_error_ = std::string("no ") + key + " in " + bin("third-party-client-toolchain.txt");
        return;
      }
    for (const char* family : {"common", "scan", "status"}) {
      const auto [rc, out] =
          run({tools.at("idlc"), "-Wno-implicit-extensibility", "-I", source_path("idl"), "-o",
               (*dir_ / "types").string(), source_path(std::string("idl/") + family + ".idl")},
              (*dir_ / "idlc.log").string());
      if (rc != 0) {
        *build_error_ = "idlc " + std::string(family) + ".idl: " + out;
        return;
      }
    }
    std::vector<std::string> cc = {tools.at("cc"), "-std=c11", "-Wall", "-Wextra",
                                   "-Werror",      "-O2",      "-I",    (*dir_ / "types").string()};
    // Cyclone's include directories (a ;-list from CMake), then the sources and the library.
    std::stringstream includes(tools.at("dds_include"));
    for (std::string d; std::getline(includes, d, ';');) cc.insert(cc.end(), {"-I", d});
    cc.push_back((*dir_ / "robot_client.c").string());
    for (const char* family : {"common", "scan", "status"})
      cc.push_back((*dir_ / "types" / (std::string(family) + ".c")).string());
    cc.insert(cc.end(), {tools.at("dds_library"), "-lm", "-o", (*dir_ / "robot_client").string()});
    const auto [rc, out] = run(cc, (*dir_ / "cc.log").string(), seconds(120));
    if (rc != 0) *build_error_ = "cc: " + out;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
    delete scratch_;  // removed unless a test of the suite failed
    scratch_ = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(build_error_->empty()) << *build_error_; }

  static std::string path(const std::string& name) { return (*dir_ / name).string(); }

  static testing_support::ScratchDir* scratch_;
  static fs::path* dir_;
  static std::string* build_error_;
};
testing_support::ScratchDir* ThirdPartyClient::scratch_ = nullptr;
fs::path* ThirdPartyClient::dir_ = nullptr;
std::string* ThirdPartyClient::build_error_ = new std::string();

// What the client is made of: the only quoted includes are Cyclone's dds/dds.h and the headers
// idlc generated, and the binary needs Cyclone's library and the C and maths libraries only.
TEST_F(ThirdPartyClient, IsBuiltFromTheIdlAndCycloneAlone) {
  const std::string source = read(*dir_ / "robot_client.c");
  const std::set<std::string> generated = {"common.h", "scan.h", "status.h"};
  const std::regex include_line(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  int quoted = 0;
  std::istringstream lines(source);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, include_line)) continue;
    const std::string header = m[2];
    if (m[1] == "<") {
      EXPECT_EQ(header.find("comap"), std::string::npos) << line;
      continue;
    }
    ++quoted;
    EXPECT_TRUE(header == "dds/dds.h" || generated.count(header)) << "not from the IDL: " << line;
  }
  EXPECT_GE(quoted, 2);
  EXPECT_EQ(source.find("comap::"), std::string::npos);

  const auto [rc, out] =
      run({toolchain().at("readelf"), "-d", path("robot_client")}, path("readelf.log"));
  ASSERT_EQ(rc, 0) << out;
  const std::regex needed_line(R"(\(NEEDED\)\s+Shared library: \[([^\]]+)\])");
  std::set<std::string> needed;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), needed_line);
       it != std::sregex_iterator(); ++it)
    needed.insert((*it)[1]);
  ASSERT_FALSE(needed.empty()) << out;
  for (const auto& lib : needed)
    EXPECT_TRUE(lib.rfind("libddsc.so", 0) == 0 || lib.rfind("libm.so", 0) == 0 ||
                lib.rfind("libc.so", 0) == 0)
        << "the client needs " << lib;
  EXPECT_TRUE(std::any_of(needed.begin(), needed.end(),
                          [](const std::string& l) { return l.rfind("libddsc.so", 0) == 0; }));
}

TEST_F(ThirdPartyClient, DoesASlavesJobAgainstARealMaster) {
  std::ofstream(path("fleet.yaml")) << "fleet: outsiders\nrobots:\n  - id: " << kRobot << "\n";
  ReservedDomain domain;
  std::vector<std::string> master_argv = {bin("comap-master"), "--store",
                                          path("master.db"),   "--fleet",
                                          path("fleet.yaml"),  "--no-registration"};
  for (const auto& f : domain.flags()) master_argv.push_back(f);
  ChildProcess master(master_argv, path("master.log"));
  ASSERT_TRUE(master.wait_for_output("listening on domain", seconds(20))) << master.output();

  // The client reads the Cyclone profile the way any Cyclone application can: a config URI.
  const auto [rc, out] = run(
      {path("robot_client"), "--domain", std::to_string(domain.id()), "--config",
       "file://" + source_path("deployments/cyclone/loopback.xml"), "--robot", kRobot, "--scans",
       std::to_string(kScans), "--reject-one", "--resend-after", "3", "--timeout", "15"},
      path("client.log"), seconds(30));
  EXPECT_EQ(rc, 0) << out << "\nmaster:\n" << master.output();
  const json summary = summary_of(out);
  ASSERT_TRUE(summary.is_object()) << out;
  EXPECT_EQ(summary["stored"], kScans) << out;
  EXPECT_EQ(summary["rejected"], 1) << out;
  EXPECT_EQ(summary["unacknowledged"], 0) << out;
  // The invalid scan (the last seq, a quaternion of norm != 1) came back with the documented
  // reason: "<reason>: <detail>".
  const std::string rejected_seq = std::to_string(kScans + 1);
  EXPECT_NE(out.find("ack seq=" + rejected_seq + " status=ACK_REJECTED reason=non_rigid_pose: "),
            std::string::npos)
      << out;
  ASSERT_TRUE(master.running()) << master.output();

  std::vector<std::string> query = {bin("comap-query")};
  for (const auto& f : settled_flags()) query.push_back(f);
  for (const auto& f : domain.flags()) query.push_back(f);
  query.push_back("stats");
  const auto [qrc, qout] = run(query, path("query.log"), kSettledRunTimeout);
  ASSERT_EQ(qrc, 0) << qout;
  const json stats = json::parse(qout.substr(qout.find('{')));
  // Exactly the client's scans, fused: every return it sent is a point of the map.
  EXPECT_EQ(stats["scans"], kScans) << stats.dump();
  EXPECT_EQ(stats["scans_per_robot"][kRobot], kScans) << stats.dump();
  EXPECT_EQ(stats["robots"], 1);
  EXPECT_GT(stats["points"].get<std::int64_t>(), 0);
  EXPECT_EQ(stats["points"], summary["returns"]) << stats.dump();
  EXPECT_GT(stats["voxels"].get<std::int64_t>(), 0);
  EXPECT_EQ(stats["rejected"], 1);
  EXPECT_EQ(stats["rejected_by_reason"]["non_rigid_pose"], 1) << stats.dump();
  // The frames as the document gives them: the fused map is the client's room, not a turned or
  // mirrored copy of it (each bound within a voxel or two of a wall, floor or ceiling).
  const double tolerance = 2 * stats["voxel_size"].get<double>() + 0.01;
  ASSERT_TRUE(stats["bounds"].is_object()) << stats.dump();
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(stats["bounds"]["min"][axis].get<double>(), 0.0, tolerance) << stats.dump();
    EXPECT_NEAR(stats["bounds"]["max"][axis].get<double>(), kRoom[axis], tolerance) << stats.dump();
  }
  // Its heartbeats were taken (the offered liveliness matched the master's 3 s lease).
  ASSERT_TRUE(stats["slaves"].contains(kRobot)) << stats.dump();
  EXPECT_EQ(stats["slaves"][kRobot]["scans_sent"], kScans + 1) << stats.dump();
  EXPECT_EQ(stats["heartbeats_refused"], 0);

  master.signal(SIGINT);
  EXPECT_EQ(master.wait_for(seconds(15)), std::optional<int>(0)) << master.output();
}

// The client publishes before any master runs (in the default partition this time), keeps
// republishing what is not acknowledged, and a master that starts late stores every scan once.
TEST_F(ThirdPartyClient, ResendsUntilALateMasterAcknowledges) {
  // The longest id the IDL carries (string<32>).
  const std::string robot = "outsider-late-0123456789abcdefgh";
  ASSERT_EQ(robot.size(), 32u);
  std::ofstream(path("late-fleet.yaml")) << "fleet: late\nrobots:\n  - id: " << robot << "\n";
  ReservedDomain domain;
  constexpr int scans = 3;
  ChildProcess client({path("robot_client"), "--domain", std::to_string(domain.id()), "--config",
                       "file://" + source_path("deployments/cyclone/loopback.xml"), "--robot",
                       robot, "--scans", std::to_string(scans), "--resend-after", "1", "--timeout",
                       "15", "--no-wait", "--default-partition"},
                      path("late-client.log"));
  // Until the first resend, no master.
  ASSERT_TRUE(client.wait_for_output("resend seq=", seconds(10))) << client.output();
  std::vector<std::string> master_argv = {bin("comap-master"),     "--store",
                                          path("late.db"),         "--fleet",
                                          path("late-fleet.yaml"), "--no-registration"};
  for (const auto& f : domain.flags()) master_argv.push_back(f);
  ChildProcess master(master_argv, path("late-master.log"));
  const auto rc = client.wait_for(seconds(20));
  EXPECT_EQ(rc, std::optional<int>(0)) << client.output() << "\nmaster:\n" << master.output();
  const json summary = summary_of(client.output());
  ASSERT_TRUE(summary.is_object()) << client.output();
  EXPECT_EQ(summary["stored"], scans) << client.output();
  EXPECT_GT(summary["resent"].get<int>(), 0) << client.output();

  std::vector<std::string> query = {bin("comap-query")};
  for (const auto& f : settled_flags()) query.push_back(f);
  for (const auto& f : domain.flags()) query.push_back(f);
  query.push_back("stats");
  const auto [qrc, qout] = run(query, path("late-query.log"), kSettledRunTimeout);
  ASSERT_EQ(qrc, 0) << qout;
  const json stats = json::parse(qout.substr(qout.find('{')));
  EXPECT_EQ(stats["scans_per_robot"][robot], scans) << stats.dump();
  EXPECT_EQ(stats["points"], summary["returns"]) << stats.dump();
  EXPECT_EQ(stats["rejected"], 0) << stats.dump();
  master.signal(SIGINT);
  EXPECT_EQ(master.wait_for(seconds(15)), std::optional<int>(0)) << master.output();
}

// The partition rule the document states: scans published in another robot's partition are
// not this robot's; the master drops them unseen (no ack, not rejected) and counts them.
TEST_F(ThirdPartyClient, GetsNoAckFromOutsideItsRobotsPartition) {
  const std::string robot = "outsider-misplaced";
  std::ofstream(path("misplaced-fleet.yaml"))
      << "fleet: misplaced\nrobots:\n  - id: " << robot << "\n  - id: outsider-other\n";
  ReservedDomain domain;
  std::vector<std::string> master_argv = {bin("comap-master"),          "--store",
                                          path("misplaced.db"),         "--fleet",
                                          path("misplaced-fleet.yaml"), "--no-registration"};
  for (const auto& f : domain.flags()) master_argv.push_back(f);
  ChildProcess master(master_argv, path("misplaced-master.log"));
  ASSERT_TRUE(master.wait_for_output("listening on domain", seconds(20))) << master.output();
  const auto [rc, out] = run(
      {path("robot_client"), "--domain", std::to_string(domain.id()), "--config",
       "file://" + source_path("deployments/cyclone/loopback.xml"), "--robot", robot, "--partition",
       "robot.outsider-other", "--scans", "1", "--resend-after", "1", "--timeout", "3"},
      path("misplaced-client.log"), seconds(20));
  EXPECT_EQ(rc, 1) << out;
  const json summary = summary_of(out);
  ASSERT_TRUE(summary.is_object()) << out;
  EXPECT_EQ(summary["unacknowledged"], 1) << out;
  EXPECT_GT(summary["resent"].get<int>(), 0) << out;

  std::vector<std::string> query = {bin("comap-query")};
  for (const auto& f : settled_flags()) query.push_back(f);
  for (const auto& f : domain.flags()) query.push_back(f);
  query.push_back("stats");
  const auto [qrc, qout] = run(query, path("misplaced-query.log"), kSettledRunTimeout);
  ASSERT_EQ(qrc, 0) << qout;
  const json stats = json::parse(qout.substr(qout.find('{')));
  EXPECT_EQ(stats["scans"], 0) << stats.dump();
  EXPECT_EQ(stats["rejected"], 0) << stats.dump();
  // Every copy of the scan and every heartbeat was dropped and counted.
  EXPECT_GE(stats["node"]["not_their_robot"].get<int>(), 1 + summary["resent"].get<int>())
      << stats.dump();
  EXPECT_FALSE(stats["slaves"].contains(robot)) << stats.dump();
  master.signal(SIGINT);
  EXPECT_EQ(master.wait_for(seconds(15)), std::optional<int>(0)) << master.output();
}

}  // namespace third_party_client_test
}  // namespace comap::testing_support
