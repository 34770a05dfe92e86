// comap bench: one JSON document with
//  - transport: scans/s from a publishing process to a receiving process (no processing),
//    beside what Cyclone's own ddsperf gives for samples of the same size, same machine;
//  - ingest: a real comap-master fed unpaced 48,000-point scans on a growing map (validation,
//    durable store, acknowledgement; registration and pose graph, fusion on the mapping
//    thread): scans/s and points/s until the map holds them all, beside scans/s acknowledged,
//    and the same without registration;
//  - latency: publish-to-fused and publish-to-acknowledged p50/p99 at a steady scan rate;
//  - micro: every Google Benchmark in tests/bench (comap cores beside their PCL peers).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "dds/cdr.h"
#include "dds/cli_options.h"
#include "dds/endpoints.h"
#include "dds/large_samples.h"
#include "dds/scan_log.h"
#include "dds/waitset.h"
#include "integration/process.h"

namespace {

using namespace comap;
using nlohmann::json;
using Steady = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds_since(Steady::time_point t) {
  return std::chrono::duration<double>(Steady::now() - t).count();
}

// Child processes: the same helper the integration tests use.
using Child = testing_support::ChildProcess;

int finish(Child& child, int sig = 0) {
  if (sig) child.signal(sig);
  const auto rc = child.wait_for(std::chrono::seconds(120));
  if (!rc) throw std::runtime_error("a benchmark child process did not finish");
  return *rc;
}

struct Setup {
  std::string bin_dir;
  std::string profile;
  std::string logs;
  std::string work;
  double seconds = 5;
  int domain = 0;
};

std::vector<dds::ScanSample> load_scans(const std::string& logs) {
  std::vector<dds::ScanSample> scans;
  for (const auto& entry : fs::directory_iterator(logs)) {
    if (entry.path().extension() != ".mcap") continue;
    dds::ScanLogReader reader(entry.path().string());
    while (auto s = reader.next()) scans.push_back(std::move(s));
  }
  if (scans.empty()) throw std::runtime_error("no scans in " + logs);
  return scans;
}

// --- transport: the receiving side, run as a child process -----------------------------
int transport_sub(const dds::DomainOptions& domain, double seconds) {
  dds::Participant participant(domain);
  dds::Reader<comap_msg_Scan> reader(participant, dds::scan_qos());
  dds::WaitSet waitset(participant);
  waitset.attach_data(reader.get());
  std::uint64_t n = 0, bytes = 0;
  Steady::time_point first{};
  Steady::time_point last{};
  const auto give_up = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                           std::chrono::duration<double>(seconds + 20));
  while (Steady::now() < give_up) {
    waitset.wait(0.5);
    const int got = reader.take_each(
        [&](const comap_msg_Scan& msg, const dds_sample_info_t&) {
          bytes += msg.image.ranges_mm._length * 3;
        },
        256);
    if (got > 0) {
      if (n == 0) first = Steady::now();
      n += got;
      last = Steady::now();
    } else if (n > 0 && seconds_since(last) > 1.0) {
      break;  // the publisher has finished
    }
  }
  const double span = std::chrono::duration<double>(last - first).count();
  std::cout
      << json{{"received", n}, {"seconds", span}, {"samples_per_s", span > 0 ? n / span : 0}}.dump()
      << std::endl;
  return 0;
}

json transport(const Setup& s, const std::vector<dds::ScanSample>& scans) {
  const std::string sub_log = s.work + "/transport_sub.json";
  Child sub({"/proc/self/exe", "transport-sub", "--domain", std::to_string(s.domain),
             "--dds-profile", s.profile, "--seconds", std::to_string(s.seconds)},
            sub_log);
  dds::Participant participant({static_cast<dds_domainid_t>(s.domain), s.profile});
  dds::Writer<comap_msg_Scan> writer(participant, dds::scan_qos());
  while (writer.matched_readers() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::uint32_t seq = 0;
  // The mean serialized size of the scans as they go on the wire (ranges, intensities,
  // angles, camera colours, the seen mask, the mesh recipe, features): ddsperf runs at it.
  std::size_t total_bytes = 0;
  for (const auto& scan : scans)
    total_bytes += dds::encode_cdr(scan.get(), &comap_msg_Scan_desc).size();
  const std::size_t sample_bytes = scans.empty() ? 0 : total_bytes / scans.size();
  const auto start = Steady::now();
  while (seconds_since(start) < s.seconds) {
    comap_msg_Scan& msg = *scans[seq % scans.size()];
    msg.seq = seq++;
    writer.write(msg);
    writer.unregister(msg);  // what the slave does once acknowledged: keeps memory flat
  }
  const double elapsed = seconds_since(start);
  finish(sub);
  json received = json::parse(sub.output());
  json out = {{"sample_bytes", sample_bytes},
              {"published", seq},
              {"publish_samples_per_s", seq / elapsed},
              {"received", received["received"]},
              {"samples_per_s", received["samples_per_s"]}};
  return out;
}

// ddsperf with the same sample size on the same machine and profile, pub and sub processes.
json ddsperf(const Setup& s, std::size_t sample_bytes) {
  const std::string size = std::to_string(sample_bytes);
  const std::string dom = std::to_string(s.domain + 1);
  setenv("CYCLONEDDS_URI", ("file://" + s.profile).c_str(), 1);
  const std::string secs = std::to_string(static_cast<int>(s.seconds) + 1);
  Child sub({"/usr/bin/ddsperf", "-i", dom, "-D", secs, "-Qminmatch:1", "sub"},
            s.work + "/ddsperf_sub.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Child pub({"/usr/bin/ddsperf", "-i", dom, "-D", secs, "-Qminmatch:1", "pub", "size", size},
            s.work + "/ddsperf_pub.txt");
  finish(pub);
  finish(sub);
  unsetenv("CYCLONEDDS_URI");
  // Lines like "... size 153600 total 80000 lost 0 delta 17000 lost 0 rate 17.00 kS/s ...":
  // the median of the per-second rates, skipping the first (start-up) second.
  const std::regex rate_re("rate ([0-9.]+) kS/s");
  std::vector<double> rates;
  std::istringstream lines(sub.output());
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, rate_re)) rates.push_back(std::stod(m[1]) * 1000);
  }
  if (rates.size() > 1) rates.erase(rates.begin());
  if (rates.empty()) return {{"error", "ddsperf printed no rate"}, {"output", sub.output()}};
  std::sort(rates.begin(), rates.end());
  return {{"sample_bytes", sample_bytes},
          {"samples_per_s", rates[rates.size() / 2]},
          {"seconds_measured", rates.size()}};
}

// --- ingest and latency against a real comap-master --------------------------------------
struct MasterRun {
  double seconds = 0;        // first send to the last scan fused (the map holds them all)
  double acked_seconds = 0;  // first send to the last acknowledgement (all stored)
  std::uint64_t scans = 0, points = 0;
  json stats;
};

// Once the master has fused every scan it acknowledged (comap-query --settled).
json query_stats(const Setup& s, int domain) {
  Child q({s.bin_dir + "/comap-query", "--domain", std::to_string(domain), "--dds-profile",
           s.profile, "--timeout", "1800", "--settled", "stats"},
          s.work + "/query.json");
  if (finish(q) != 0) throw std::runtime_error("comap-query failed: " + q.output());
  const std::string out = q.output();
  return json::parse(out.substr(out.find('{')));
}

// How the scans of the logs are fed: each pass over them moved kGrowStep metres along x from
// the last (a new copy of the building, so the map grows and every scan is registered where
// nothing was before), or the same scans at the same poses again (a warm map that no longer
// grows).
constexpr double kGrowStep = 60.0;

MasterRun feed_master(const Setup& s, int domain, const std::vector<dds::ScanSample>& scans,
                      std::uint32_t count, double rate_hz, std::size_t window, bool grow,
                      const std::vector<std::string>& master_flags = {}) {
  const std::string store = s.work + "/bench-" + std::to_string(domain) + ".db";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(store + suffix);
  std::vector<std::string> argv = {s.bin_dir + "/comap-master",
                                   "--domain",
                                   std::to_string(domain),
                                   "--dds-profile",
                                   s.profile,
                                   "--store",
                                   store};
  argv.insert(argv.end(), master_flags.begin(), master_flags.end());
  Child master(argv, s.work + "/master-" + std::to_string(domain) + ".log");
  std::vector<double> x0;  // each scan's x as logged
  for (const auto& scan : scans) x0.push_back(scan->T_world_robot.translation[0]);
  dds::Participant participant({static_cast<dds_domainid_t>(domain), s.profile});
  dds::Writer<comap_msg_Scan> writer(participant, dds::scan_qos());
  dds::Reader<comap_msg_ScanAck> acks(participant, dds::reliable_qos());
  dds::WaitSet waitset(participant);
  waitset.attach_data(acks.get());
  while (writer.matched_readers() == 0 || acks.matched_writers() == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::uint32_t sent = 0, acked = 0;
  std::uint64_t points = 0;
  const auto start = Steady::now();
  auto next = start;
  const auto period = std::chrono::duration_cast<Steady::duration>(
      std::chrono::duration<double>(rate_hz > 0 ? 1.0 / rate_hz : 0));
  while (acked < count) {
    while (sent < count && sent - acked < window && Steady::now() >= next) {
      comap_msg_Scan& msg = *scans[sent % scans.size()];
      std::snprintf(msg.robot_id, sizeof msg.robot_id, "bench-%u", sent % 3);
      msg.seq = sent;
      msg.T_world_robot.translation[0] =
          x0[sent % scans.size()] + (grow ? kGrowStep * (sent / scans.size()) : 0.0);
      for (std::uint32_t i = 0; i < msg.image.ranges_mm._length; ++i)
        points += msg.image.ranges_mm._buffer[i] > 0;
      writer.write(msg);
      ++sent;
      next = rate_hz > 0 ? next + period : Steady::now();
    }
    waitset.wait(rate_hz > 0 ? 0.005 : 0.1);
    acks.take_each(
        [&](const comap_msg_ScanAck& ack, const dds_sample_info_t&) {
          if (ack.status != comap_msg_ACK_STORED)
            throw std::runtime_error("scan not stored: " + std::string(ack.reason));
          comap_msg_Scan key{};
          std::snprintf(key.robot_id, sizeof key.robot_id, "%s", ack.robot_id);
          key.seq = ack.seq;
          writer.unregister(key);
          ++acked;
        },
        256);
  }
  MasterRun run;
  run.acked_seconds = seconds_since(start);
  run.scans = acked;
  run.points = points;
  run.stats = query_stats(s, domain);
  run.seconds = seconds_since(start);
  finish(master, SIGINT);
  return run;
}

json run_micro() {
  std::ostringstream out, err;
  benchmark::JSONReporter reporter;
  reporter.SetOutputStream(&out);
  reporter.SetErrorStream(&err);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  // Google Benchmark writes a non-finite value (the coefficient of variation of a counter
  // that is 0 in every repetition) as a bare NaN or inf, which is not JSON: null instead.
  static const std::regex non_finite(R"((:\s*)-?(NaN|nan|inf|Infinity)\b)");
  json doc = json::parse(std::regex_replace(out.str(), non_finite, "$1null"));
  json rows = json::array();
  for (const auto& b : doc["benchmarks"]) {
    json row = {{"name", b["name"]},
                {"real_time", b["real_time"]},
                {"cpu_time", b["cpu_time"]},
                {"time_unit", b["time_unit"]}};
    for (auto it = b.begin(); it != b.end(); ++it) {
      static const std::set<std::string> skip = {"name",
                                                 "real_time",
                                                 "cpu_time",
                                                 "time_unit",
                                                 "run_name",
                                                 "run_type",
                                                 "repetitions",
                                                 "repetition_index",
                                                 "threads",
                                                 "family_index",
                                                 "per_family_instance_index",
                                                 "iterations"};
      if (!skip.count(it.key())) row[it.key()] = it.value();
    }
    rows.push_back(row);
  }
  return {{"context", doc["context"]}, {"benchmarks", rows}};
}

}  // namespace

int main(int argc, char** argv) {
  dds::tune_allocator_for_large_samples();
  CLI::App app{"comap-bench: transport, ingest, latency and core benchmarks as JSON"};
  Setup s;
  s.bin_dir = fs::path("/proc/self/exe").parent_path().string();
  s.bin_dir = fs::read_symlink("/proc/self/exe").parent_path().string();
  s.profile = COMAP_SOURCE_ROOT "/deployments/cyclone/loopback.xml";
  s.logs = COMAP_SOURCE_ROOT "/sim/logs";
  s.domain = 150 + static_cast<int>(getpid() % 40);
  std::string out_path;
  bool skip_micro = false, skip_system = false;
  std::uint32_t ingest_scans = 400, latency_scans = 120;
  double latency_hz = 10;
  app.add_option("--seconds", s.seconds, "duration of each transport measurement");
  app.add_option("--ingest-scans", ingest_scans, "scans fed to the master for the ingest figure");
  app.add_option("--latency-hz", latency_hz, "scan rate of the latency measurement");
  app.add_option("--latency-scans", latency_scans, "scans in the latency measurement");
  app.add_option("--out", out_path, "also write the JSON here");
  app.add_flag("--skip-micro", skip_micro, "skip the Google Benchmarks");
  app.add_flag("--skip-system", skip_system, "skip transport, ingest and latency");
  auto* sub =
      app.add_subcommand("transport-sub", "(internal) the receiving side of the transport bench");
  dds::DomainOptions sub_domain;
  double sub_seconds = 5;
  dds::add_domain_options(*sub, sub_domain);
  sub->add_option("--seconds", sub_seconds);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") != 0 && std::strcmp(argv[i], "-h") != 0) continue;
    std::cout << app.help()
              << "Google Benchmark's own flags (--benchmark_filter=REGEX, ...) go to the core "
                 "benchmarks.\n";
    return 0;
  }
  // Google Benchmark takes its own --benchmark_* flags out of argv first.
  benchmark::Initialize(&argc, argv);
  CLI11_PARSE(app, argc, argv);
  if (sub->parsed()) return transport_sub(sub_domain, sub_seconds);

  try {
    s.work = (fs::temp_directory_path() / ("comap-bench-" + std::to_string(getpid()))).string();
    fs::create_directories(s.work);
    json result = {{"machine", {{"cores", std::thread::hardware_concurrency()}}}};
    if (!skip_system) {
      auto scans = load_scans(s.logs);
      std::cerr << "[bench] transport (" << s.seconds << " s each: comap, then ddsperf)\n";
      json t = transport(s, scans);
      json d = ddsperf(s, t["sample_bytes"].get<std::size_t>());
      const double ratio = d.contains("samples_per_s")
                               ? t["samples_per_s"].get<double>() / d["samples_per_s"].get<double>()
                               : 0;
      result["transport"] = {{"comap", t},
                             {"ddsperf", d},
                             {"ratio_to_ddsperf", ratio},
                             {"target_ratio", 0.5},
                             {"meets_target", ratio >= 0.5}};
      // Distinct scans on a growing map: with registration and the pose graph (the default
      // master), and without (--no-registration), in the same run.
      for (const bool registration : {true, false}) {
        const std::string key = registration ? "ingest" : "ingest_no_registration";
        std::cerr << "[bench] " << key << " (" << ingest_scans
                  << " scans, unpaced, the map growing)\n";
        const MasterRun ingest =
            feed_master(s, s.domain + (registration ? 2 : 4), scans, ingest_scans, 0, 64, true,
                        registration ? std::vector<std::string>{}
                                     : std::vector<std::string>{"--no-registration"});
        // Fused per second (the map holding them), beside stored and acknowledged per second
        // (what the slaves wait for: mapping runs on its own thread).
        const double sps = ingest.scans / ingest.seconds;
        const double target = registration ? 60 : 100;
        result[key] = {{"scans", ingest.scans},
                       {"seconds", ingest.seconds},
                       {"scans_per_s", sps},
                       {"acked_seconds", ingest.acked_seconds},
                       {"acked_scans_per_s", ingest.scans / ingest.acked_seconds},
                       {"latency_publish_to_ack", ingest.stats["latency_publish_to_ack"]},
                       {"points_per_s", ingest.points / ingest.seconds},
                       {"voxels", ingest.stats["voxels"]},
                       {"registration", ingest.stats["registration"]},
                       {"latency_under_load", ingest.stats["latency_publish_to_fused"]},
                       {"target_scans_per_s", target},
                       {"meets_target", sps >= target}};
      }
      std::cerr << "[bench] latency (" << latency_scans << " scans at " << latency_hz << " Hz)\n";
      const MasterRun paced =
          feed_master(s, s.domain + 3, scans, latency_scans, latency_hz, 64, true);
      const json lat = paced.stats["latency_publish_to_fused"];
      result["latency"] = {{"rate_hz", latency_hz},
                           {"scans", paced.scans},
                           {"publish_to_fused", lat},
                           {"publish_to_ack", paced.stats["latency_publish_to_ack"]},
                           {"target_p50_ms", 20},
                           {"meets_target", lat.is_object() && lat["p50_ms"].get<double>() < 20}};
    }
    if (!skip_micro) {
      std::cerr << "[bench] core benchmarks\n";
      result["micro"] = run_micro();
    }
    const std::string text = result.dump(2);
    std::cout << text << "\n";
    if (!out_path.empty()) std::ofstream(out_path) << text << "\n";
    fs::remove_all(s.work);
  } catch (const std::exception& e) {
    std::cerr << "comap-bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
