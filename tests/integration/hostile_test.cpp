// A hostile participant on the master's domain, while a normal slave replays its log: scans
// that break every rule of the wire contract (docs/wire-contract.md), fake heartbeats and
// requests meant to forge log lines. Each bad scan is acknowledged as rejected with its
// reason and counted; the master answers every query meanwhile; its store holds exactly the
// normal slave's scans; no line of its log was written by the hostile participant.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "dds/bounded_string.h"
#include "dds/endpoints.h"
#include "dds/robot_partition.h"
#include "dds/scan_convert.h"
#include "dds/waitset.h"
#include "geometry/pose.h"
#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace hostile_test {

namespace fs = std::filesystem;
using nlohmann::json;
using std::chrono::seconds;
using Steady = std::chrono::steady_clock;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kForged = "FORGED-LINE";  // what a forged log line would start with

// A small valid scan of rosi-2 (in the fleet, never replayed here): the base every hostile
// scan corrupts one thing of.
scan::ScanRecord valid_scan(std::uint32_t seq) {
  range::RosiModel model;
  model.rows = 12;
  model.beams = 40;
  scan::ScanRecord record;
  record.robot_id = "rosi-2";
  record.seq = seq;
  record.stamp = comap::now();
  record.T_world_robot = geometry::planar_pose(1, 1, 0, 0.1);
  record.image = model.empty_image();
  record.image.ranges.assign(record.image.size(), 3.0f);
  scan::Feature door;
  door.feature_class = "door";
  door.centre = Eigen::Vector3d(2, 1, 1);
  for (auto& corner : door.corners) corner = door.centre;
  record.features.push_back(door);
  return record;
}

struct Hostile {
  std::string name;
  std::string reason;  // the expected reject reason; "" when DDS itself must drop it
  std::function<void(scan::ScanRecord&)> record;
  std::function<void(comap_msg_Scan&)> wire = [](comap_msg_Scan&) {};
};

// NaN, +Inf and -Inf in every floating-point field of a scan (every element of the poses,
// the covariance, a feature and the mesh recipe; the first and last beam and row angle).
std::vector<Hostile> non_finite_everywhere() {
  using M = comap_msg_Scan&;
  struct Field {
    std::string name;
    std::function<void(M, double)> set;
  };
  std::vector<Field> fields;
  const auto add = [&](std::string name, std::function<void(M, double)> set) {
    fields.push_back({std::move(name), std::move(set)});
  };
  const auto index = [](const char* name, int i) { return name + ("[" + std::to_string(i) + "]"); };
  for (int i = 0; i < 3; ++i) {
    add(index("T_world_robot.translation", i),
        [i](M m, double v) { m.T_world_robot.translation[i] = v; });
    add(index("T_robot_sensor.translation", i),
        [i](M m, double v) { m.T_robot_sensor.translation[i] = v; });
    add(index("features[0].centre", i),
        [i](M m, double v) { m.features._buffer[0].centre[i] = v; });
    add(index("features[0].normal", i),
        [i](M m, double v) { m.features._buffer[0].normal[i] = v; });
  }
  for (int i = 0; i < 4; ++i) {
    add(index("T_world_robot.rotation_xyzw", i),
        [i](M m, double v) { m.T_world_robot.rotation_xyzw[i] = v; });
    add(index("T_robot_sensor.rotation_xyzw", i),
        [i](M m, double v) { m.T_robot_sensor.rotation_xyzw[i] = v; });
  }
  for (int i = 0; i < 36; ++i)
    add(index("pose_covariance", i), [i](M m, double v) { m.pose_covariance[i] = v; });
  for (int i = 0; i < 12; ++i)
    add(index("features[0].corners", i),
        [i](M m, double v) { m.features._buffer[0].corners[i] = v; });
  for (int i = 0; i < 2; ++i)
    add(index("features[0].size", i), [i](M m, double v) { m.features._buffer[0].size[i] = v; });
  add("features[0].confidence",
      [](M m, double v) { m.features._buffer[0].confidence = static_cast<float>(v); });
  add("image.beam_angles[0]",
      [](M m, double v) { m.image.beam_angles._buffer[0] = static_cast<float>(v); });
  add("image.beam_angles[last]", [](M m, double v) {
    m.image.beam_angles._buffer[m.image.beam_angles._length - 1] = static_cast<float>(v);
  });
  add("image.row_angles[0]",
      [](M m, double v) { m.image.row_angles._buffer[0] = static_cast<float>(v); });
  add("image.row_angles[last]", [](M m, double v) {
    m.image.row_angles._buffer[m.image.row_angles._length - 1] = static_cast<float>(v);
  });
  // Beside otherwise valid recipe values (a recipe of zeros is "no mesh").
  add("mesh.edge_factor", [](M m, double v) {
    m.mesh = {static_cast<float>(v), 0.005f, 1.0f, false};
  });
  add("mesh.range_noise", [](M m, double v) {
    m.mesh = {2.0f, static_cast<float>(v), 1.0f, false};
  });
  add("mesh.noise_factor", [](M m, double v) {
    m.mesh = {2.0f, 0.005f, static_cast<float>(v), false};
  });

  std::vector<Hostile> cases;
  const std::pair<const char*, double> values[] = {{"NaN", kNan}, {"+Inf", kInf}, {"-Inf", -kInf}};
  for (const auto& field : fields)
    for (const auto& [label, value] : values)
      cases.push_back({std::string(label) + " in " + field.name, "non_finite",
                       [](scan::ScanRecord&) {},
                       [set = field.set, value = value](M m) { set(m, value); }});
  return cases;
}

// A sequence longer than its IDL bound, with a buffer that holds every element it claims (so
// the writer reads only memory the test owns): the writer refuses it, or the master's reader
// drops it on deserializing; it never reaches the master's code.
template <typename Seq, typename T>
void point_past_bound(Seq& seq, std::vector<T>& storage) {
  seq._buffer = storage.data();
  seq._length = seq._maximum = static_cast<std::uint32_t>(storage.size());
  seq._release = false;
}

std::vector<Hostile> catalogue() {
  using R = scan::ScanRecord&;
  using M = comap_msg_Scan&;
  const auto none = [](R) {};
  std::vector<Hostile> cases = {
      {"unknown robot", "unknown_robot", [](R r) { r.robot_id = "intruder"; }},
      {"robot id with a newline", "unknown_robot",
       [](R r) { r.robot_id = std::string("rosi-2\n") + kForged; }},
      {"robot id not UTF-8", "unknown_robot", [](R r) { r.robot_id = "rosi-\xC3\x28"; }},
      {"feature class not UTF-8", "bad_text", [](R r) { r.features[0].feature_class = "do\xFFr"; }},
      {"feature class with a newline", "bad_text",
       [](R r) { r.features[0].feature_class = std::string("door\n") + kForged; }},
      {"too many rows", "oversized",
       [](R r) {
         range::RosiModel m;
         m.rows = 2000;
         m.beams = 2;
         r.image = m.empty_image();
         r.image.ranges.assign(r.image.size(), 2.0f);
       }},
      {"too many columns", "oversized",
       [](R r) {
         range::RosiModel m;
         m.rows = 2;
         m.beams = 3000;
         r.image = m.empty_image();
         r.image.ranges.assign(r.image.size(), 2.0f);
       }},
      {"huge dimensions, few ranges", "oversized", none,
       [](M m) { m.image.rows = m.image.cols = 65535; }},
      {"rows x cols disagrees with the ranges", "bad_size", none, [](M m) { m.image.cols += 1; }},
      {"NaN translation", "non_finite", none, [](M m) { m.T_world_robot.translation[0] = kNan; }},
      {"Inf quaternion", "non_finite", none, [](M m) { m.T_robot_sensor.rotation_xyzw[2] = kInf; }},
      {"NaN covariance", "non_finite", none, [](M m) { m.pose_covariance[13] = kNan; }},
      {"Inf beam angle", "non_finite", none,
       [](M m) { m.image.beam_angles._buffer[5] = static_cast<float>(kInf); }},
      {"NaN row angle", "non_finite", none,
       [](M m) { m.image.row_angles._buffer[2] = static_cast<float>(kNan); }},
      {"NaN feature confidence", "non_finite", none,
       [](M m) { m.features._buffer[0].confidence = static_cast<float>(kNan); }},
      {"Inf feature normal", "non_finite", none,
       [](M m) { m.features._buffer[0].normal[1] = kInf; }},
      {"NaN mesh edge factor", "non_finite", none,
       [](M m) {
         m.mesh.edge_factor = static_cast<float>(kNan);
         m.mesh.range_noise = 0.005f;
       }},
      {"NaN mesh noise without an edge factor", "non_finite", none,
       [](M m) { m.mesh.noise_factor = static_cast<float>(kNan); }},
      {"negative mesh edge factor", "bad_mesh_recipe", none,
       [](M m) {
         m.mesh.edge_factor = -3.0f;
         m.mesh.range_noise = 0.005f;
       }},
      {"non-rigid pose", "non_rigid_pose", none,
       [](M m) { m.T_world_robot.rotation_xyzw[3] = 1.7; }},
      {"robot 100 km away", "pose_out_of_bounds", none,
       [](M m) { m.T_world_robot.translation[1] = 1e5; }},
      {"sensor 50 m off the robot", "pose_out_of_bounds", none,
       [](M m) { m.T_robot_sensor.translation[2] = 50; }},
      {"asymmetric covariance", "bad_covariance", none, [](M m) { m.pose_covariance[1] = 1e-3; }},
      {"no return at all", "empty_scan",
       [](R r) { std::fill(r.image.ranges.begin(), r.image.ranges.end(), 0.0f); }},
      {"stamp before the epoch", "bad_stamp", none, [](M m) { m.stamp = -1; }},
      {"stamp a day ahead", "bad_stamp", none,
       [](M m) { m.stamp += std::int64_t{86'400} * 1'000'000'000; }},
      {"stamp at the end of time", "bad_stamp", none,
       [](M m) { m.stamp = std::numeric_limits<std::int64_t>::max(); }},
      {"stamp at the start of time", "bad_stamp", none,
       [](M m) { m.stamp = std::numeric_limits<std::int64_t>::min(); }},
      {"non-rigid sensor mount", "non_rigid_pose", none,
       [](M m) { m.T_robot_sensor.rotation_xyzw[0] = 0.5; }},
      {"a scaled rotation (|q| = 2)", "non_rigid_pose", none,
       [](M m) {
         for (double& q : m.T_world_robot.rotation_xyzw) q *= 2;
       }},
      {"robot at 1e300 m", "pose_out_of_bounds", none,
       [](M m) { m.T_world_robot.translation[0] = 1e300; }},
      {"65 features (bound 64)", "", none,
       [keep = std::make_shared<std::vector<comap_msg_Feature>>()](M m) {
         keep->assign(65, m.features._buffer[0]);
         point_past_bound(m.features, *keep);
       }},
      {"4097 beam angles (bound 4096)", "", none,
       [keep = std::make_shared<std::vector<float>>(4097, 0.0f)](M m) {
         point_past_bound(m.image.beam_angles, *keep);
       }},
      {"262145 ranges (bound 262144)", "", none,
       [keep = std::make_shared<std::vector<std::uint16_t>>(262145, 3000)](M m) {
         m.image.rows = 1;
         m.image.cols = 65535;
         point_past_bound(m.image.ranges_mm, *keep);
       }},
  };
  for (auto& c : non_finite_everywhere()) cases.push_back(std::move(c));
  return cases;
}

// The stored scans, (robot, seq) -> payload, read from the master's SQLite file beside it (a
// read-only connection; WAL lets it read while the master writes).
std::map<std::pair<std::string, std::uint32_t>, std::vector<std::uint8_t>> stored_scans(
    const std::string& db) {
  std::map<std::pair<std::string, std::uint32_t>, std::vector<std::uint8_t>> out;
  sqlite3* conn = nullptr;
  if (sqlite3_open_v2(db.c_str(), &conn, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "cannot open " << db << ": " << sqlite3_errmsg(conn);
    sqlite3_close(conn);
    return out;
  }
  sqlite3_busy_timeout(conn, 5000);
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(conn, "SELECT robot_id, seq, payload FROM scans", -1, &stmt, nullptr) ==
      SQLITE_OK) {
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, 2));
      out[{reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)),
           static_cast<std::uint32_t>(sqlite3_column_int64(stmt, 1))}] =
          std::vector<std::uint8_t>(bytes, bytes + sqlite3_column_bytes(stmt, 2));
    }
  } else {
    ADD_FAILURE() << "cannot read " << db << ": " << sqlite3_errmsg(conn);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(conn);
  return out;
}

// A topic descriptor that names the Scan type but lays out `real`: its samples are CDR that
// ends where `real` ends, i.e. a Scan truncated there. No type information (so DDS matches
// it by type name, as it matches a peer without XTypes data).
dds_topic_descriptor_t posing_as_scan(const dds_topic_descriptor_t& real) {
  return {real.m_size,
          real.m_align,
          real.m_flagset & ~static_cast<std::uint32_t>(DDS_TOPIC_XTYPES_METADATA),
          real.m_nkeys,
          comap_msg_Scan_desc.m_typename,
          real.m_keys,
          real.m_nops,
          real.m_ops,
          real.m_meta,
          {nullptr, 0},
          {nullptr, 0},
          real.restrict_data_representation};
}

// A writer of `desc`'s samples on the scan topic; waits (up to 10 s) for the master's reader.
struct TruncatedScanWriter {
  TruncatedScanWriter(dds_entity_t participant, const dds_topic_descriptor_t& desc)
      : desc_(desc),
        topic_(
            dds::check(dds_create_topic(participant, &desc_, dds::TopicTraits<comap_msg_Scan>::name,
                                        nullptr, nullptr),
                       "creating the truncated scan topic")),
        writer_(
            dds::check(dds_create_writer(participant, topic_.get(), dds::scan_qos().get(), nullptr),
                       "creating the truncated scan writer")) {}
  bool matched(seconds timeout) const {
    const auto deadline = Steady::now() + timeout;
    while (Steady::now() < deadline) {
      dds_publication_matched_status_t st{};
      dds_get_publication_matched_status(writer_.get(), &st);
      if (st.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  dds_return_t write(const void* sample) const { return dds_write(writer_.get(), sample); }

  dds_topic_descriptor_t desc_;
  dds::Entity topic_, writer_;
};

class Hostility : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.emplace("hostile");
    dir_ = scratch_->path();
    std::ofstream(path("fleet.yaml")) << "fleet: t\nrobots:\n  - id: rosi-1\n  - id: rosi-2\n";
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // argv with the domain flags right after the binary (before any subcommand).
  std::vector<std::string> with_domain(std::vector<std::string> argv) const {
    const auto flags = domain_.flags();
    argv.insert(argv.begin() + 1, flags.begin(), flags.end());
    return argv;
  }
  json stats(const std::string& log) const {
    const auto [rc, out] =
        run(with_domain({bin("comap-query"), "--timeout", "5", "--settled", "stats"}), path(log),
            seconds(20));
    if (rc != 0 || out.find('{') == std::string::npos) return json(nullptr);
    return json::parse(out.substr(out.find('{')));
  }

  ReservedDomain domain_;
  std::optional<testing_support::ScratchDir> scratch_;  // removed unless the test failed
  fs::path dir_;
};

// Two phases. While the normal slave replays its log: the catalogue (every case one scan of
// rosi-2, a fleet robot never replayed here), fake heartbeats and forged requests. Then, with
// the normal slave's scans stored and a snapshot of the store taken: a flood from several ids
// at ten times the rate the normal slave was served at, scans of rosi-1 from a writer in
// rosi-2's partition, and truncated CDR; afterwards the store is byte-identical.
TEST_F(Hostility, EveryHostileMessageIsRejectedWhileANormalSlaveIsServedAndQueriesAnswered) {
  const auto test_start = Steady::now();
  ChildProcess master(with_domain({bin("comap-master"), "--store", path("m.db"), "--fleet",
                                   path("fleet.yaml"), "--no-registration"}),
                      path("master.log"));
  ASSERT_TRUE(master.wait_for_output("listening on domain", seconds(20))) << master.output();

  // Queries all along, from their own processes.
  std::atomic<bool> querying{true};
  std::atomic<int> asked{0}, unanswered{0};
  std::thread queries([&] {
    while (querying) {
      ++asked;
      if (stats("query-loop.log").is_null()) ++unanswered;
    }
  });
  const auto stop_queries = [&] {
    querying = false;
    if (queries.joinable()) queries.join();
  };
  // Whatever ends the test early (a failed assertion, an exception) stops the queries first.
  struct OnExit {
    std::function<void()> run;
    ~OnExit() { run(); }
  } stop_queries_on_exit{stop_queries};

  // The normal slave replays its log meanwhile.
  std::pair<int, std::string> slave;
  double slave_seconds = 0;
  std::thread normal([&] {
    const auto start = Steady::now();
    slave = run(with_domain({bin("comap-slave"), "--id", "rosi-1", "--replay",
                             source_path("sim/logs/rosi-1.mcap"), "--exit-when-done", "--report",
                             path("rosi-1.json"), "--outbox", path("rosi-1.outbox")}),
                path("rosi-1.log"), seconds(90));
    slave_seconds = std::chrono::duration<double>(Steady::now() - start).count();
  });
  OnExit join_normal{[&] {
    if (normal.joinable()) normal.join();
  }};

  // The hostile participant: same domain, the C API through comap's thin wrappers.
  const dds::DomainOptions domain{static_cast<dds_domainid_t>(domain_.id()),
                                  source_path("deployments/cyclone/loopback.xml")};
  dds::Participant participant(domain);
  dds::Writer<comap_msg_Scan> scans(participant, dds::scan_qos());
  dds::Reader<comap_msg_ScanAck> acks(participant, dds::reliable_qos());
  dds::Writer<comap_msg_SlaveStatus> status(participant, dds::status_qos());
  dds::Writer<comap_msg_MapRequest> requests(participant, dds::reliable_qos());
  dds::WaitSet waitset(participant);
  waitset.attach_data(acks.get());

  const auto cases = catalogue();
  std::map<std::pair<std::string, std::uint32_t>, std::size_t> case_of;
  std::vector<std::string> write_failures;
  for (std::uint32_t i = 0; i < cases.size(); ++i) {
    scan::ScanRecord record = valid_scan(1000 + i);
    cases[i].record(record);
    dds::WireScan wire(record);
    cases[i].wire(wire.msg());
    case_of[{record.robot_id, record.seq}] = i;
    try {
      scans.write(wire.msg());
    } catch (const std::exception& e) {
      // Only a sample DDS itself refuses may fail here (Cyclone may check the IDL bounds
      // when serializing, or leave it to the reader's deserializer).
      if (!cases[i].reason.empty())
        write_failures.push_back(cases[i].name + ": " + e.what());
      else
        std::printf("[ measured ] %s: refused by the writer (%s)\n", cases[i].name.c_str(),
                    e.what());
    }
  }
  // Heartbeats of made-up robots (and one meant to forge a line), as fast as they go, once
  // the master's status reader has matched (best effort: before that they are lost).
  const auto status_deadline = Steady::now() + seconds(10);
  while (status.matched_readers() == 0 && Steady::now() < status_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GE(status.matched_readers(), 1u) << "the master's status reader never matched";
  comap_msg_SlaveStatus beat{};
  for (int i = 0; i < 2000; ++i) {
    dds::copy_bounded(beat.robot_id,
                      i == 0 ? std::string("rosi-2\n") + kForged : "fake-" + std::to_string(i));
    status.write(beat);
  }
  // Requests meant to forge a line: in the client id, the request id, a broken filter.
  comap_msg_MapRequest request{};
  dds::copy_bounded(request.client_id, std::string("evil\n") + kForged);
  dds::copy_bounded(request.request_id, std::string("r1\n") + kForged);
  request.query = comap_msg_QUERY_LANDMARKS;
  dds::copy_bounded(request.filter, std::string("{\"x\": \n") + kForged);
  requests.write(request);

  std::map<std::size_t, comap_msg_ScanAck> received;
  std::size_t expected_acks = 0;
  for (const auto& c : cases) expected_acks += !c.reason.empty();
  const auto deadline = Steady::now() + seconds(30);
  while (received.size() < expected_acks && Steady::now() < deadline) {
    waitset.wait(0.5);
    acks.take_each([&](const comap_msg_ScanAck& ack, const dds_sample_info_t&) {
      const auto it = case_of.find({ack.robot_id, ack.seq});
      if (it != case_of.end()) received[it->second] = ack;
    });
  }
  if (normal.joinable()) normal.join();

  ASSERT_EQ(slave.first, 0) << slave.second << "\n--- master ---\n" << master.output();
  ASSERT_TRUE(master.running()) << master.output();
  for (const auto& failure : write_failures) ADD_FAILURE() << "hostile write failed: " << failure;
  std::map<std::string, int> by_reason;
  int missing_acks = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto it = received.find(i);
    if (cases[i].reason.empty()) {
      EXPECT_EQ(it, received.end()) << cases[i].name << ": expected DDS to drop it";
      continue;
    }
    if (it == received.end()) {
      ADD_FAILURE() << cases[i].name << ": no acknowledgement";
      ++missing_acks;
      continue;
    }
    EXPECT_EQ(it->second.status, comap_msg_ACK_REJECTED) << cases[i].name;
    EXPECT_EQ(std::string(it->second.reason).rfind(cases[i].reason + ":", 0), 0u)
        << cases[i].name << ": " << it->second.reason;
    ++by_reason[cases[i].reason];
  }

  const json report = json::parse(std::ifstream(path("rosi-1.json")));
  const json s = stats("query-final.log");
  ASSERT_FALSE(s.is_null()) << master.output();
  // The store holds exactly the normal slave's scans.
  EXPECT_EQ(report["rejected"], 0) << report;
  EXPECT_EQ(report["pending"], 0) << report;
  EXPECT_EQ(s["scans"], report["stored"]) << s.dump();
  EXPECT_EQ(s["scans_per_robot"].size(), 1u) << s.dump();
  for (const auto& [reason, n] : by_reason)
    EXPECT_EQ(s["rejected_by_reason"][reason], n) << reason << ": " << s["rejected_by_reason"];
  // Heartbeats: only the fleet's slave is kept; every fake one is refused and counted.
  EXPECT_EQ(s["slaves"].size(), 1u) << s["slaves"].dump();
  EXPECT_GE(s["heartbeats_refused"].get<int>(), 1) << s.dump();  // best effort: some may drop
  EXPECT_LE(s["heartbeats_refused"].get<int>(), 2000) << s.dump();

  // ---- Phase 2: the store as it is now must not change by one byte.
  const auto before = stored_scans(path("m.db"));
  EXPECT_EQ(before.size(), report["stored"].get<std::size_t>());
  const int voxels_before = s["voxels"].get<int>();
  // The normal slave's own acks (it has exited, so all of them came) are not phase 2's.
  while (acks.take_each([](const comap_msg_ScanAck&, const dds_sample_info_t&) {}, 256) > 0) {
  }

  // Scans for rosi-1 from a writer that offered only rosi-2's partition: dropped, counted,
  // logged; valid content, so one that got through would change the store.
  dds::Writer<comap_msg_Scan> in_rosi2(
      participant, dds::in_partition(dds::scan_qos(), dds::robot_partition("rosi-2")));
  // Truncated CDR: samples whose bytes end after a ScanAck's fields (robot id, seq, then
  // nothing a scan needs) or a SlaveStatus's (robot id, stamp, pose; no covariance, image).
  // (A participant of its own, in the domain this process has already created: its topic
  // has the scan topic's name with another layout.)
  const dds::Entity truncator(dds::check(
      dds_create_participant(static_cast<dds_domainid_t>(domain_.id()), nullptr, nullptr),
      "creating the truncating participant"));
  const TruncatedScanWriter cut_after_seq(truncator.get(), posing_as_scan(comap_msg_ScanAck_desc));
  const TruncatedScanWriter cut_after_pose(truncator.get(),
                                           posing_as_scan(comap_msg_SlaveStatus_desc));
  EXPECT_TRUE(cut_after_seq.matched(seconds(10))) << "the master's reader never matched";
  EXPECT_TRUE(cut_after_pose.matched(seconds(10))) << "the master's reader never matched";
  for (std::uint32_t i = 0; i < 20; ++i) {
    comap_msg_ScanAck a{};
    dds::copy_bounded(a.robot_id, "rosi-2");
    a.seq = 7000 + i;
    EXPECT_EQ(cut_after_seq.write(&a), DDS_RETCODE_OK);
    comap_msg_SlaveStatus st{};
    dds::copy_bounded(st.robot_id, "rosi-2");
    st.stamp = to_nanoseconds(comap::now());
    st.T_world_robot.rotation_xyzw[3] = 1;
    EXPECT_EQ(cut_after_pose.write(&st), DDS_RETCODE_OK);
  }
  // The master logs at most 20 rejections one by one per report period (then a count): the
  // impostor's scans go first in a new period, so their drops are logged one by one.
  const auto periods = [&] {
    const std::string out = master.output();
    std::size_t n = 0;
    for (auto at = out.find("] map: "); at != std::string::npos; at = out.find("] map: ", at + 1))
      ++n;
    return n;
  };
  const std::size_t periods_before = periods();
  const auto period_deadline = Steady::now() + seconds(8);
  while (periods() == periods_before && Steady::now() < period_deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  constexpr std::uint32_t kImpostorScans = 20;
  for (std::uint32_t i = 0; i < kImpostorScans; ++i) {
    scan::ScanRecord claim = valid_scan(5000 + i);
    claim.robot_id = "rosi-1";
    in_rosi2.write(dds::WireScan(claim).msg());
  }

  // The flood: ten times the rate the normal slave's scans were stored at, from each of five
  // ids at once: three unknown robots, rosi-2 with stamps an hour ahead, and rosi-1 replaying
  // its own sequence numbers 0..7 with other content.
  const double normal_rate = report["stored"].get<double>() / std::max(slave_seconds, 0.1);
  const double flood_rate = 10 * normal_rate;  // per id
  const std::vector<std::string> flood_ids = {"flood-a", "flood-b", "flood-c", "rosi-2", "rosi-1"};
  const auto flood_for = std::chrono::milliseconds(3000);
  std::map<std::string, std::uint32_t> flood_sent;
  // Every flood scan is acknowledged: rejected with its reason, or a duplicate.
  std::map<std::string, std::map<std::string, std::uint32_t>> outcome;  // id -> outcome -> n
  std::uint32_t flood_acked = 0;
  const auto count_flood_ack = [&](const comap_msg_ScanAck& ack, const dds_sample_info_t&) {
    const std::string id = ack.robot_id;
    const bool flood_seq = id == "rosi-1" ? ack.seq < 8 : ack.seq >= 20000;
    if (std::find(flood_ids.begin(), flood_ids.end(), id) == flood_ids.end() || !flood_seq) return;
    const std::string reason(ack.reason);
    ++outcome[id][ack.status == comap_msg_ACK_DUPLICATE  ? "duplicate"
                  : ack.status == comap_msg_ACK_REJECTED ? reason.substr(0, reason.find(':'))
                                                         : "stored"];
    ++flood_acked;
  };
  const auto flood_start = Steady::now();
  const int asked_before_flood = asked.load();
  for (std::uint32_t k = 0; Steady::now() - flood_start < flood_for; ++k) {
    const auto tick = flood_start + std::chrono::duration_cast<Steady::duration>(
                                        std::chrono::duration<double>(k / flood_rate));
    std::this_thread::sleep_until(tick);
    for (const auto& id : flood_ids) {
      scan::ScanRecord flood = valid_scan(id == "rosi-1" ? k % 8 : 20000 + k);
      flood.robot_id = id;
      if (id == "rosi-2") flood.stamp += std::chrono::hours(1);
      if (id == "rosi-1") flood.T_world_robot = geometry::planar_pose(5, 5, 0, 1.0 + k);
      if (scans.try_write(dds::WireScan(flood).msg())) ++flood_sent[id];
    }
    acks.take_each(count_flood_ack);
  }
  const double flood_seconds = std::chrono::duration<double>(Steady::now() - flood_start).count();
  const int asked_during_flood = asked.load() - asked_before_flood;
  const int unanswered_by_flood_end = unanswered.load();

  std::uint32_t flood_total = 0;
  for (const auto& [id, n] : flood_sent) flood_total += n;
  const auto flood_deadline = Steady::now() + seconds(15);
  while (flood_acked < flood_total && Steady::now() < flood_deadline) {
    waitset.wait(0.5);
    acks.take_each(count_flood_ack, 256);
  }
  // The impostor's scans are counted once each as not their robot's (never acknowledged).
  json after;
  const auto count_deadline = Steady::now() + seconds(10);
  do {
    after = stats("query-after.log");
  } while (!after.is_null() && after["node"]["not_their_robot"].get<int>() < int{kImpostorScans} &&
           Steady::now() < count_deadline);
  stop_queries();
  ASSERT_FALSE(after.is_null()) << master.output();
  for (const auto& id : {"flood-a", "flood-b", "flood-c"})
    EXPECT_EQ(outcome[id]["unknown_robot"], flood_sent[id]) << id;
  EXPECT_EQ(outcome["rosi-2"]["bad_stamp"], flood_sent["rosi-2"]);
  EXPECT_EQ(outcome["rosi-1"]["duplicate"], flood_sent["rosi-1"]);
  for (const auto& [id, by] : outcome) EXPECT_EQ(by.count("stored"), 0u) << id;
  EXPECT_EQ(after["node"]["not_their_robot"].get<int>(), int{kImpostorScans}) << after.dump();
  EXPECT_EQ(after["scans"], s["scans"]);
  EXPECT_EQ(after["voxels"].get<int>(), voxels_before);
  EXPECT_EQ(after["scans_per_robot"].size(), 1u) << after.dump();
  EXPECT_EQ(after["rejected_by_reason"]["unknown_robot"].get<std::uint32_t>(),
            s["rejected_by_reason"]["unknown_robot"].get<std::uint32_t>() + flood_sent["flood-a"] +
                flood_sent["flood-b"] + flood_sent["flood-c"]);
  // Queries were answered throughout, the flood included.
  EXPECT_GE(asked.load(), 1);
  EXPECT_GE(asked_during_flood, 1);
  EXPECT_EQ(unanswered.load(), 0) << "of " << asked.load() << " stats queries ("
                                  << unanswered_by_flood_end << " by the end of the flood)";

  // No line of the master's log starts with (or holds) the hostile text unescaped; the
  // rejections were logged with the reason.
  master.signal(SIGINT);
  EXPECT_EQ(master.wait_for(seconds(15)), std::optional<int>(0));
  EXPECT_EQ(stored_scans(path("m.db")), before) << "the stored scans changed";
  const std::string log = master.output();
  std::istringstream lines(log);
  std::string line;
  int forged = 0;
  while (std::getline(lines, line))
    if (line.rfind(kForged, 0) == 0) ++forged;
  EXPECT_EQ(forged, 0) << log;
  // The truncated samples reached the master's reader and its deserializer refused each one
  // (Cyclone's own warning, in the master's output).
  int truncated_refused = 0;
  const std::string refused = "deserialization comap/scan/comap::msg::Scan failed";
  for (auto at = log.find(refused); at != std::string::npos; at = log.find(refused, at + 1))
    ++truncated_refused;
  EXPECT_EQ(truncated_refused, 40) << log;
  EXPECT_NE(log.find(std::string("rosi-2\\x0A") + kForged), std::string::npos) << log;
  EXPECT_NE(log.find("rejected scan intruder#1000: unknown_robot"), std::string::npos) << log;
  EXPECT_NE(log.find("dropped a scan of robot 'rosi-1' from a writer outside that robot's "
                     "partition"),
            std::string::npos)
      << log;
  std::printf(
      "[ measured ] %zu hostile scans (%d acknowledged as rejected, %d without an ack), 2000 "
      "fake heartbeats, 1 forged request; %u impostor scans, 40 truncated ones\n",
      cases.size(), static_cast<int>(received.size()), missing_acks, kImpostorScans);
  std::printf(
      "[ measured ] flood: %u scans from %zu ids in %.1f s (%.1f/s per id = 10 x the normal "
      "slave's %.2f scans/s); %d stats queries during it; %d of %d answered in all; %zu stored "
      "scans byte-identical; test %.1f s\n",
      flood_total, flood_ids.size(), flood_seconds, flood_rate, normal_rate, asked_during_flood,
      asked.load() - unanswered.load(), asked.load(), before.size(),
      std::chrono::duration<double>(Steady::now() - test_start).count());
}

// CLI11's own range checks let NaN through (it fails both comparisons); every numeric flag of
// the robots' binaries refuses it, and infinities, naming the flag.
TEST_F(Hostility, ANonFiniteFlagIsRefusedNamingTheFlag) {
  const std::vector<std::vector<std::string>> cases = {
      {bin("comap-master"), "--check-config", "--voxel-size", "nan"},
      {bin("comap-master"), "--check-config", "--slave-expiry", "NaN"},
      {bin("comap-master"), "--check-config", "--stereo-rate", "inf"},
      {bin("comap-slave"), "--id", "rosi-1", "--replay", source_path("sim/logs/rosi-1.mcap"),
       "--mesh-edge-factor", "nan"},
      {bin("comap-slave"), "--id", "rosi-1", "--replay", source_path("sim/logs/rosi-1.mcap"),
       "--resend-after", "nan"},
      {bin("comap-slave"), "--id", "rosi-1", "--replay", source_path("sim/logs/rosi-1.mcap"),
       "--rate", "-inf"},
      {bin("comap-query"), "--timeout", "nan", "stats"},
  };
  for (const auto& argv : cases) {
    const std::string flag = argv[argv.size() - 2 - (argv.back() == "stats")];
    const auto [rc, out] = run(with_domain(argv), path("flag.log"), seconds(20));
    EXPECT_NE(rc, 0) << flag << ":\n" << out;
    EXPECT_NE(out.find(flag), std::string::npos) << flag << ":\n" << out;
    EXPECT_NE(out.find("finite"), std::string::npos) << flag << ":\n" << out;
  }
}

}  // namespace hostile_test
}  // namespace comap::testing_support
