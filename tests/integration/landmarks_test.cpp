// The master's landmark map from its stereo camera, end to end: the simulated camera
// (comap-sim stereo-camera) publishes on comap/stereo as a camera driver would; the master
// extracts landmarks on its stereo thread, publishes them on comap/landmarks and answers
// comap-query landmarks; the map is compared with the world's doors and extinguishers.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "dds/endpoints.h"
#include "dds/waitset.h"
#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace landmarks_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::seconds;

json query(const ReservedDomain& domain, const std::vector<std::string>& args,
           const std::string& log) {
  std::vector<std::string> argv = {bin("comap-query")};
  for (const auto& f : settled_flags()) argv.push_back(f);
  for (const auto& f : domain.flags()) argv.push_back(f);
  argv.insert(argv.end(), args.begin(), args.end());
  const auto [rc, out] = run(argv, log, kSettledRunTimeout);
  EXPECT_EQ(rc, 0) << out;
  if (rc != 0) return json::object();
  const auto start = out.find_first_of("[{");
  return json::parse(out.substr(start));
}

TEST(Landmarks, MasterMapsDoorsAndExtinguishersFromItsStereoCamera) {
  const testing_support::ScratchDir scratch("landmarks");  // removed unless the test failed
  const fs::path& dir = scratch.path();
  ReservedDomain domain;
  constexpr int kFrames = 24;
  std::vector<std::string> argv = {bin("comap-master"), "--store", (dir / "m.db").string(),
                                   "--stereo-topic"};
  std::vector<std::string> camera_argv = {
      bin("comap-sim"), "stereo-camera",
      "--scenario",     source_path("sim/scenarios/office.yaml"),
      "--frames",       std::to_string(kFrames),
      "--rate",         "10"};
  for (const auto& f : domain.flags()) argv.push_back(f), camera_argv.push_back(f);

  // A subscriber on comap/landmarks, as a slave localizing on the feature map would be.
  dds::Participant participant(
      {static_cast<dds_domainid_t>(domain.id()), source_path("deployments/cyclone/loopback.xml")});
  dds::Reader<comap_msg_Landmark> landmarks(participant, dds::latched_qos());
  dds::WaitSet waitset(participant);
  waitset.attach_data(landmarks.get());

  ChildProcess master(argv, (dir / "master.log").string());
  ChildProcess camera(camera_argv, (dir / "camera.log").string());
  int frames = 0, dropped = 0;
  const auto deadline = std::chrono::steady_clock::now() + seconds(120);
  std::set<std::uint32_t> published;
  while (frames + dropped < kFrames && std::chrono::steady_clock::now() < deadline) {
    waitset.wait(0.5);
    landmarks.take_each([&](const comap_msg_Landmark& lm, const dds_sample_info_t&) {
      published.insert(lm.landmark_id);
    });
    const json stats = query(domain, {"stats"}, (dir / "q.log").string());
    if (stats.contains("landmarks") && stats["landmarks"].is_object())
      frames = stats["landmarks"]["frames"].get<int>();
    if (stats.contains("stereo") && stats["stereo"].is_object())
      dropped = stats["stereo"]["dropped"].get<int>();
  }
  // At 10 Hz the mapping keeps up; a frame may drop only when this machine stalls it.
  ASSERT_EQ(frames + dropped, kFrames) << master.output();
  EXPECT_LE(dropped, 2);
  // The camera exits once the master's reader acknowledged every frame.
  EXPECT_EQ(camera.wait_for(seconds(30)), std::optional<int>(0)) << camera.output();

  const json all = query(domain, {"landmarks"}, (dir / "q.log").string());
  ASSERT_TRUE(all.is_array());
  std::ofstream(dir / "landmarks.json") << all.dump();
  const auto [rc, out] =
      run({bin("comap-sim"), "eval-landmark-map", "--landmarks", (dir / "landmarks.json").string(),
           "--scenario", source_path("sim/scenarios/office.yaml")},
          (dir / "eval.log").string());
  ASSERT_EQ(rc, 0) << out;
  const json eval = json::parse(out.substr(out.find('{')));
  std::cout << "landmarks vs world: " << eval["per_class"].dump() << "\n";
  const auto& doors = eval["per_class"]["door"];
  EXPECT_GE(doors.value("matched", 0), 4) << eval.dump();
  EXPECT_LE(doors.value("false_positives", 0), 1) << eval.dump();
  EXPECT_LT(doors.value("centre_error_median", 1.0), 0.10);
  EXPECT_GE(eval["per_class"]["fire_extinguisher"].value("matched", 0), 2) << eval.dump();

  // Every landmark the master holds was published on comap/landmarks.
  for (const auto& lm : all) EXPECT_TRUE(published.count(lm["id"].get<std::uint32_t>())) << lm;

  // Filters: class, and near a point.
  const json doors_only = query(domain, {"landmarks", "--class", "door"}, (dir / "q.log").string());
  for (const auto& lm : doors_only) EXPECT_EQ(lm["class"], "door");
  ASSERT_FALSE(doors_only.empty());
  const auto& p = doors_only[0]["position"];
  const json near = query(
      domain,
      {"landmarks", "--near", std::to_string(p[0].get<double>()),
       std::to_string(p[1].get<double>()), std::to_string(p[2].get<double>()), "--radius", "0.5"},
      (dir / "q.log").string());
  ASSERT_GE(near.size(), 1u);
  EXPECT_EQ(near[0]["id"], doors_only[0]["id"]);

  master.signal(SIGINT);
  EXPECT_EQ(master.wait_for(seconds(15)), std::optional<int>(0)) << master.output();
}

}  // namespace landmarks_test
}  // namespace comap::testing_support
