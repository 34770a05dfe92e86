// comap-load-bench: one comap-master and N replaying comap-slave processes on this host (a
// loopback domain of its own), each slave sending 48,000-point RoSi scans at `rate` times the
// RoSi rate (one scan per 6 s); for each N and rate it measures what the master sustains:
//   - loss: scans not acknowledged as stored (or already stored), and scans not in the map;
//   - ingest: scans stored per second over the sending phase, beside the offered rate;
//   - latency: first send to acknowledgement, as each slave saw it (p50, p99, max, all slaves);
//   - the master's CPU (cores used) and memory (peak resident set) while the slaves send;
//   - mapping: how long after the last acknowledgement the map held every scan (the master
//     registers and fuses on its own thread, node/mapping_worker.h), and its publish-to-fused
//     latency.
// One JSON object per run on stdout, a table on stderr. Every process runs on this machine. On a
// fleet each slave has its own computer; here the slaves run at a lower priority (nice
// `--slave-nice`, default 10) so that their CPU is what the master leaves, not what it waits
// for; and their outboxes are on a memory file system (`--outbox-dir`, default /dev/shm), as
// each robot syncs its own disk on a fleet: here 32 outboxes syncing twice per scan on the
// master's disk would measure that disk's syncs per second, not the master. The master's
// store is on the real disk (`--out`). Even so the figures are a lower bound of what a master
// with the machine to itself sustains.
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "integration/process.h"

namespace {

namespace fs = std::filesystem;
using comap::testing_support::bin;
using comap::testing_support::ChildProcess;
using comap::testing_support::ReservedDomain;
using comap::testing_support::source_path;
using nlohmann::json;
using Steady = std::chrono::steady_clock;

constexpr double kRosiScanPeriodS = 6.0;  // one range image per 6 s (the RoSi's half turn)

double since(Steady::time_point t) {
  return std::chrono::duration<double>(Steady::now() - t).count();
}

// User + system CPU seconds of a process so far (/proc/PID/stat, fields 14 and 15).
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(in, line);
  const auto close = line.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; fields >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) {
      stime = std::stod(field);
      break;
    }
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// A /proc/PID/status value in KiB (VmRSS, VmHWM), or -1.
long status_kib(pid_t pid, const std::string& key) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string k;
  long value = -1;
  while (status >> k)
    if (k == key + ":") return status >> value, value;
  return -1;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

struct RunOptions {
  int slaves = 8;
  double rate_factor = 1;  // times the RoSi rate
  bool registration = true;
  int slave_nice = 10;
  double settle_timeout_s = 900;
  fs::path out;
  fs::path outbox_dir;
};

json run_once(const RunOptions& o) {
  const fs::path dir = o.out / ("slaves-" + std::to_string(o.slaves) + "-rate-" +
                                std::to_string(static_cast<int>(o.rate_factor)) + "x");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path outboxes = o.outbox_dir / dir.filename();
  fs::remove_all(outboxes);
  fs::create_directories(outboxes);
  ReservedDomain domain;
  const auto with_domain = [&](std::vector<std::string> argv) {
    const auto flags = domain.flags();
    argv.insert(argv.begin() + 1, flags.begin(), flags.end());
    return argv;
  };
  {
    std::ofstream fleet(dir / "fleet.yaml");
    fleet << "fleet: load\nrange_noise: 0.005\nrobots:\n";
    for (int i = 1; i <= o.slaves; ++i) fleet << "  - id: rosi-" << i << "\n";
  }
  std::vector<std::string> master_argv =
      with_domain({bin("comap-master"), "--store", (dir / "master.db").string(), "--fleet",
                   (dir / "fleet.yaml").string()});
  if (!o.registration) master_argv.push_back("--no-registration");
  ChildProcess master(master_argv, (dir / "master.log").string());
  if (!master.wait_for_output("listening on domain", std::chrono::seconds(30)))
    throw std::runtime_error("the master did not start: " + master.output());

  const double rate_hz = o.rate_factor / kRosiScanPeriodS;
  const std::vector<std::string> logs = {"sim/logs/rosi-1.mcap", "sim/logs/rosi-2.mcap",
                                         "sim/logs/rosi-3.mcap"};
  const double cpu_before = cpu_seconds(master.pid());
  const auto start = Steady::now();
  std::vector<std::unique_ptr<ChildProcess>> slaves;
  long peak_rss_kib = 0;
  const auto sample_rss = [&] {
    peak_rss_kib = std::max(peak_rss_kib, status_kib(master.pid(), "VmRSS"));
  };
  // All slaves join first and discover each other and the master (33 participants); their
  // first scans come kDiscoveryS later, spread over one scan period (robots are not
  // synchronized), so what is measured is the fleet at work, not its discovery.
  constexpr double kDiscoveryS = 8;
  for (int i = 1; i <= o.slaves; ++i) {
    const std::string id = "rosi-" + std::to_string(i);
    const double first_scan_s = kDiscoveryS + i / rate_hz / o.slaves;
    std::vector<std::string> argv = with_domain(
        {bin("comap-slave"), "--id", id, "--replay", source_path(logs[(i - 1) % logs.size()]),
         "--rate", std::to_string(rate_hz), "--start-delay",
         std::to_string(std::max(0.0, first_scan_s - since(start))), "--exit-when-done", "--report",
         (dir / (id + ".json")).string(), "--outbox", (outboxes / (id + ".outbox")).string()});
    argv.insert(argv.begin(), {"/usr/bin/nice", "-n", std::to_string(o.slave_nice)});
    slaves.push_back(std::make_unique<ChildProcess>(argv, (dir / (id + ".log")).string()));
  }
  while (since(start) < kDiscoveryS) {
    sample_rss();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double cpu_at_first_scan = cpu_seconds(master.pid());
  const auto first_scan = Steady::now();
  // Each slave's log holds 7-8 scans: at the rate, plus time for the last acknowledgements.
  const auto deadline = Steady::now() + std::chrono::seconds(static_cast<int>(9 / rate_hz) + 120);
  int failed = 0;
  for (auto& s : slaves) {
    while (s->running() && Steady::now() < deadline) {
      sample_rss();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const auto rc = s->wait_for(std::chrono::milliseconds(0));
    if (!rc || *rc != 0) ++failed;
  }
  const double sending_s = since(first_scan);
  const double cpu_sending = cpu_seconds(master.pid()) - cpu_at_first_scan;
  sample_rss();

  // Every acknowledged scan in the map: how long mapping trails the acknowledgements.
  const auto settle_start = Steady::now();
  const auto [query_rc, query_out] = comap::testing_support::run(
      with_domain({bin("comap-query"), "--timeout", std::to_string(o.settle_timeout_s), "--settled",
                   "stats"}),
      (dir / "query.log").string(),
      std::chrono::seconds(static_cast<int>(o.settle_timeout_s) + 60));
  const double settle_s = since(settle_start);
  const double cpu_total = cpu_seconds(master.pid()) - cpu_before;
  const long hwm_kib = status_kib(master.pid(), "VmHWM");
  json stats = json(nullptr);
  if (query_rc == 0 && query_out.find('{') != std::string::npos)
    stats = json::parse(query_out.substr(query_out.find('{')));
  if (!stats.is_object()) {  // not settled in time: what the map holds now
    const auto [rc, text] = comap::testing_support::run(
        with_domain({bin("comap-query"), "--timeout", "30", "stats"}),
        (dir / "query-unsettled.log").string(), std::chrono::seconds(60));
    if (rc == 0 && text.find('{') != std::string::npos)
      stats = json::parse(text.substr(text.find('{')));
  }
  master.signal(SIGINT);
  master.wait_for(std::chrono::seconds(60));
  fs::remove_all(outboxes);

  std::uint64_t scans = 0, stored = 0, already = 0, rejected = 0, pending = 0, resends = 0,
                timeouts = 0;
  std::vector<double> latencies;
  for (int i = 1; i <= o.slaves; ++i) {
    std::ifstream in(dir / ("rosi-" + std::to_string(i) + ".json"));
    if (!in) continue;
    const json r = json::parse(in);
    scans += r.value("scans", 0u);
    stored += r.value("stored", 0u);
    already += r.value("already_stored", 0u);
    rejected += r.value("rejected", 0u);
    pending += r.value("pending", 0u);
    resends += r.value("resends", 0u);
    timeouts += r.value("publish_timeouts", 0u);
    for (const double s : r.value("ack_latency_s", std::vector<double>{})) latencies.push_back(s);
  }
  const std::uint64_t in_map = stats.is_object() ? stats.value("scans", 0u) : 0u;
  json out = {
      {"slaves", o.slaves},
      {"rate_factor", o.rate_factor},
      {"registration", o.registration},
      {"offered_scans_per_s", o.slaves * rate_hz},
      {"offered_points_per_s", o.slaves * rate_hz * 48000},
      {"scans", scans},
      {"stored", stored},
      {"already_stored", already},
      {"rejected", rejected},
      {"pending", pending},
      {"resends", resends},
      {"publish_timeouts", timeouts},
      {"slaves_failed", failed},
      {"lost", scans - std::min(scans, stored + already)},
      {"in_map", in_map},
      {"sending_s", sending_s},
      {"ingest_scans_per_s", sending_s > 0 ? stored / sending_s : 0},
      {"ack_latency_ms",
       {{"count", latencies.size()},
        {"p50", quantile(latencies, 0.5) * 1e3},
        {"p99", quantile(latencies, 0.99) * 1e3},
        {"max", quantile(latencies, 1.0) * 1e3}}},
      {"master_cpu_cores_sending", sending_s > 0 ? cpu_sending / sending_s : 0},
      {"master_cpu_s_total", cpu_total},
      {"master_rss_peak_mib", peak_rss_kib / 1024.0},
      {"master_hwm_mib", hwm_kib / 1024.0},
      {"map_settled", query_rc == 0},
      {"map_settled_after_s", settle_s},
      {"slave_nice", o.slave_nice},
      {"outboxes", outboxes.string()},
      {"master_latency_publish_to_ack",
       stats.is_object() ? stats["latency_publish_to_ack"] : json()},
      {"master_latency_taken_to_ack", stats.is_object() ? stats["latency_taken_to_ack"] : json()},
      {"latency_publish_to_fused", stats.is_object() ? stats["latency_publish_to_fused"] : json()},
      {"dir", dir.string()}};
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "comap-load-bench: one master and N replaying slaves at k times the RoSi rate; loss, "
      "ingest rate, acknowledgement latency, master CPU and memory (JSON lines)"};
  std::vector<int> slave_counts = {8, 16, 32};
  std::vector<double> rates = {1, 10};
  bool no_registration = false;
  int slave_nice = 10;
  double settle_timeout = 900;
  std::string outbox_dir = "/dev/shm/comap-load-bench-" + std::to_string(getpid());
  std::string out = (fs::temp_directory_path() / "comap-load-bench").string();
  app.add_option("--slaves", slave_counts, "slave counts, e.g. 8,16,32")->delimiter(',');
  app.add_option("--rates", rates, "multiples of the RoSi rate (1 scan / 6 s), e.g. 1,10")
      ->delimiter(',');
  app.add_flag("--no-registration", no_registration, "the master fuses scans as sent");
  app.add_option("--out", out, "directory for the runs' stores, reports and logs");
  app.add_option("--outbox-dir", outbox_dir,
                 "where the slaves' outboxes go (default: a memory file system, see above)");
  app.add_option("--slave-nice", slave_nice, "the slaves' nice value (they share this host)")
      ->check(CLI::Range(0, 19));
  app.add_option("--settle-timeout", settle_timeout,
                 "seconds to wait after the last acknowledgement for the map to hold every scan")
      ->check(CLI::Range(1.0, 3600.0));
  CLI11_PARSE(app, argc, argv);
  for (const int n : slave_counts)
    if (n < 1 || n > 100) return std::fprintf(stderr, "--slaves: 1..100 each\n"), 2;
  for (const double r : rates)
    if (!(r > 0 && r <= 100)) return std::fprintf(stderr, "--rates: (0, 100] each\n"), 2;

  std::fprintf(stderr,
               "slaves  rate  offered/s  stored  lost  in_map  ingest/s  ack p50/p99/max ms  "
               "master cores  peak MiB  map settled s\n");
  int status = 0;
  for (const double rate : rates)
    for (const int n : slave_counts) {
      try {
        const json r =
            run_once({n, rate, !no_registration, slave_nice, settle_timeout, out, outbox_dir});
        std::printf("%s\n", r.dump().c_str());
        std::fflush(stdout);
        const json& l = r["ack_latency_ms"];
        std::fprintf(
            stderr,
            "%6d  %3.0fx  %9.2f  %6llu  %4llu  %6llu  %8.2f  %6.0f/%5.0f/%5.0f     %5.2f  "
            "   %8.0f  %8.1f\n",
            n, rate, r["offered_scans_per_s"].get<double>(),
            static_cast<unsigned long long>(r["stored"].get<std::uint64_t>()),
            static_cast<unsigned long long>(r["lost"].get<std::uint64_t>()),
            static_cast<unsigned long long>(r["in_map"].get<std::uint64_t>()),
            r["ingest_scans_per_s"].get<double>(), l["p50"].get<double>(), l["p99"].get<double>(),
            l["max"].get<double>(), r["master_cpu_cores_sending"].get<double>(),
            r["master_rss_peak_mib"].get<double>(), r["map_settled_after_s"].get<double>());
        if (r["lost"] != 0) status = 1;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "comap-load-bench: %d slaves at %gx: %s\n", n, rate, e.what());
        status = 1;
      }
    }
  fs::remove_all(outbox_dir);
  return status;
}
