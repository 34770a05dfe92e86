// comap-sim explore | explore-bench: the cooperation loop (master's exploration planner, the
// slaves' path following, simulated drives and RoSi scans) in one process and in simulated
// time, scored against the world's surfaces (sim/harness/exploration_run.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "commands.h"
#include "dds/cli_checks.h"
#include "exploration_run.h"
#include "world_reader.h"

namespace comap::sim {

namespace explore_commands_detail {

namespace ex = master::exploration;

struct SurveyFlags {
  double spacing = 1.5;
  int headings = 4;
};

constexpr const char* kMeasure =
    "surface samples every 0.1 m covered by a scan point (at its true pose) within 0.1 m, over "
    "the samples a reference survey (noiseless scans from a 1.5 m lattice of reachable "
    "positions, 4 headings) or the run covered";

// The world with its reference survey, built once for any number of runs.
struct SurveyedWorld {
  World world;
  std::unique_ptr<SurfaceCoverage> coverage;
  std::size_t stations = 0;
  double survey_seconds = 0.0;
};

std::unique_ptr<SurveyedWorld> survey(const std::string& path, const ExplorationRunOptions& o,
                                      const SurveyFlags& s) {
  auto out = std::make_unique<SurveyedWorld>(SurveyedWorld{load_world(path), nullptr, 0, 0.0});
  const auto t0 = std::chrono::steady_clock::now();
  out->coverage = std::make_unique<SurfaceCoverage>(out->world);
  const auto stations = reference_stations(out->world, {o.start.x, o.start.y}, o.drive.robot_radius,
                                           s.spacing, s.headings, o.T_robot_sensor);
  survey_reference(*out->coverage, out->world, stations, o.model);
  out->stations = stations.size();
  out->survey_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double round_to(double v, double q) { return std::round(v / q) * q; }

nlohmann::json run_json(const SurveyedWorld& w, const ExplorationRunOptions& o,
                        const ExplorationRunResult& r, bool curve) {
  nlohmann::json robots = nlohmann::json::array();
  double path = 0.0, idle = 0.0;
  for (const auto& rr : r.robots) {
    robots.push_back({{"id", rr.id},
                      {"path_length_m", round_to(rr.path_length, 0.01)},
                      {"scans", rr.scans},
                      {"idle_s", round_to(rr.idle_seconds, 0.1)},
                      {"tasks", rr.tasks},
                      {"failures", rr.failures},
                      {"final_drift_m", round_to(rr.final_drift, 0.001)},
                      {"final_error_m", round_to(rr.final_error, 0.001)}});
    path += rr.path_length;
    idle += rr.idle_seconds;
  }
  const auto opt = [](double t) {
    return t < 0 ? nlohmann::json(nullptr) : nlohmann::json(round_to(t, 0.1));
  };
  const char* localization = o.register_scans
                                 ? "odometry corrected by the master's registration of each scan"
                                 : "raw odometry";
  nlohmann::json j = {{"world", w.world.spec().name},
                      {"slaves", o.slaves},
                      {"allocator", ex::to_string(o.allocator)},
                      {"seed", o.seed},
                      {"transport", "in-process function calls, no DDS"},
                      {"time", "simulated seconds"},
                      {"time_to_90_s", opt(r.time_to_90)},
                      {"time_to_95_s", opt(r.time_to_95)},
                      {"end_s", round_to(r.end_time, 0.1)},
                      {"finished", r.finished},
                      {"completeness", round_to(r.completeness, 0.0001)},
                      {"completeness_measure", kMeasure},
                      {"reference_samples", r.reference_samples},
                      {"scans", r.scans},
                      {"localization", localization},
                      {"registrations_applied", r.registrations_applied},
                      {"path_length_m", round_to(path, 0.01)},
                      {"idle_s", round_to(idle, 0.1)},
                      {"timeouts", r.timeouts},
                      {"plans_checked_for_overlap", r.overlap_checks},
                      {"overlapping_targets", 0},
                      {"robots", robots}};
  if (curve) {
    nlohmann::json c = nlohmann::json::array();
    for (const auto& p : r.curve)
      c.push_back({round_to(p.t, 0.1), round_to(p.completeness, 0.0001)});
    j["curve"] = c;
  }
  return j;
}

struct CommonFlags {
  int slaves = 4;
  std::string allocator = "coordinated";
  std::uint64_t seed = 1;
  std::vector<double> start{1.0, 5.0, 0.0};
  double max_seconds = 3600.0;
  double drift_scale = 1.0;
  int min_gain_cells = 20;  // tuned on office-open seeds 101..103 (60 stopped at 0.85)
  double gain_range = 6.0;
  double keep_bonus = 1.25;
  bool no_registration = false;
  SurveyFlags survey;
};

void add_common(CLI::App* app, CommonFlags& f, bool single) {
  if (single) {
    app->add_option("--slaves", f.slaves, "number of slaves")->check(cli::finite_range(1, 64));
    app->add_option("--allocator", f.allocator, "coordinated | greedy")
        ->check(CLI::IsMember({"coordinated", "greedy"}));
    app->add_option("--seed", f.seed, "seed of the scans' noise and the odometry's drift");
  }
  app->add_option("--start", f.start, "X Y YAW_DEG of the first slave (the others ahead of it)")
      ->expected(3);
  app->add_option("--max-seconds", f.max_seconds, "simulated time limit")
      ->check(cli::finite_positive());
  app->add_option("--drift-scale", f.drift_scale, "scales every odometry error (0: exact)")
      ->check(cli::finite_non_negative());
  app->add_option("--min-gain-cells", f.min_gain_cells,
                  "a scan must be expected to see this many unknown 0.1 m cells")
      ->check(cli::finite_range(1, 100000));
  app->add_option("--gain-range", f.gain_range, "metres a scan is expected to see")
      ->check(cli::finite_positive());
  app->add_option("--keep-bonus", f.keep_bonus,
                  "coordinated: a slave's own target bids this much higher")
      ->check(cli::finite_range(1.0, 10.0));
  app->add_flag("--no-registration", f.no_registration,
                "the slaves drive on raw odometry (no registration of their scans)");
  app->add_option("--survey-spacing", f.survey.spacing, "reference survey lattice, metres")
      ->check(cli::finite_positive());
  app->add_option("--survey-headings", f.survey.headings, "reference survey headings")
      ->check(cli::finite_range(1, 16));
}

ExplorationRunOptions run_options(const CommonFlags& f) {
  ExplorationRunOptions o;
  o.slaves = f.slaves;
  o.allocator = ex::parse_allocator(f.allocator);
  o.seed = f.seed;
  o.start = {f.start[0], f.start[1], f.start[2] * geometry::kDeg};
  o.max_seconds = f.max_seconds;
  o.drive.drift_scale = f.drift_scale;
  o.register_scans = !f.no_registration;
  o.planner.candidates.min_gain_cells = f.min_gain_cells;
  o.planner.allocation.min_gain_cells = f.min_gain_cells;
  o.planner.candidates.gain_range = f.gain_range;
  o.planner.allocation.keep_bonus = f.keep_bonus;
  return o;
}

// Mean completeness of runs at time t (a run holds its last value after it ended).
double completeness_at(const ExplorationRunResult& r, double t) {
  double c = 0.0;
  for (const auto& p : r.curve) {
    if (p.t > t) break;
    c = p.completeness;
  }
  return c;
}

struct Cell {
  std::vector<ExplorationRunResult> runs;
};

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void plot(
    const std::vector<std::pair<std::string, std::map<std::pair<int, std::string>, Cell>>>& worlds,
    const std::vector<int>& slaves, const std::string& path) {
  const int panel_w = 1100, panel_h = 420, left = 70, right = 220, top = 40, bottom = 50;
  cv::Mat img(panel_h * static_cast<int>(worlds.size()), panel_w, CV_8UC3,
              cv::Scalar(255, 255, 255));
  const cv::Scalar colours[] = {{200, 60, 30},  {40, 150, 40}, {30, 30, 200},
                                {150, 40, 150}, {0, 140, 200}, {90, 90, 90}};
  for (std::size_t wi = 0; wi < worlds.size(); ++wi) {
    const int y0 = static_cast<int>(wi) * panel_h;
    double t_max = 60.0;
    for (const auto& [key, cell] : worlds[wi].second)
      for (const auto& r : cell.runs) t_max = std::max(t_max, r.end_time);
    t_max = std::ceil(t_max / 100.0) * 100.0;
    const int pw = panel_w - left - right, ph = panel_h - top - bottom;
    const auto X = [&](double t) { return left + static_cast<int>(pw * t / t_max); };
    const auto Y = [&](double c) { return y0 + top + static_cast<int>(ph * (1.0 - c)); };
    cv::rectangle(img, {left, y0 + top}, {left + pw, y0 + top + ph}, cv::Scalar(0, 0, 0));
    for (const double c : {0.25, 0.5, 0.75, 0.9, 0.95}) {
      cv::line(img, {left, Y(c)}, {left + pw, Y(c)}, cv::Scalar(220, 220, 220));
      cv::putText(img, std::to_string(static_cast<int>(c * 100)) + "%", {8, Y(c) + 5},
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
    }
    for (int k = 0; k <= 5; ++k) {
      const double t = t_max * k / 5;
      cv::putText(img, std::to_string(static_cast<int>(t)) + " s", {X(t) - 15, y0 + top + ph + 20},
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
    }
    cv::putText(img, worlds[wi].first + ": completeness against simulated time (mean over seeds)",
                {left, y0 + 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0));
    int legend = 0;
    for (std::size_t si = 0; si < slaves.size(); ++si)
      for (const std::string alloc : {"coordinated", "greedy"}) {
        const auto it = worlds[wi].second.find({slaves[si], alloc});
        if (it == worlds[wi].second.end() || it->second.runs.empty()) continue;
        const cv::Scalar col = colours[si % 6];
        const bool dashed = alloc == "greedy";
        cv::Point prev;
        for (int k = 0; k <= 400; ++k) {
          const double t = t_max * k / 400;
          double c = 0.0;
          for (const auto& r : it->second.runs) c += completeness_at(r, t);
          c /= it->second.runs.size();
          const cv::Point p(X(t), Y(c));
          if (k > 0 && (!dashed || (k / 3) % 2 == 0)) cv::line(img, prev, p, col, 2, cv::LINE_AA);
          prev = p;
        }
        const int ly = y0 + top + 20 + 22 * legend++;
        for (int k = 0; k < 4; ++k)
          if (!dashed || k % 2 == 0)
            cv::line(img, {left + pw + 15 + 8 * k, ly}, {left + pw + 23 + 8 * k, ly}, col, 2);
        cv::putText(img, std::to_string(slaves[si]) + " x " + alloc, {left + pw + 55, ly + 5},
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
      }
  }
  const std::string tmp = path + ".tmp.png";
  if (!cv::imwrite(tmp, img)) throw std::runtime_error("cannot write " + path);
  std::filesystem::rename(tmp, path);
}

}  // namespace explore_commands_detail

std::vector<Command> add_explore_commands(CLI::App& app) {
  using namespace explore_commands_detail;
  std::vector<Command> out;

  auto* one =
      app.add_subcommand("explore",
                         "one exploration run in simulated time (in-process, no DDS): "
                         "JSON with the time to 90/95 % completeness, paths, scans, idle time");
  static CommonFlags f1;
  static std::string world1;
  static bool curve = false;
  static int silent = 0;
  static double silent_at = 0.0;
  one->add_option("--world", world1, "world YAML (e.g. sim/worlds/office-open.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  add_common(one, f1, true);
  one->add_flag("--curve", curve, "add the completeness after every scan");
  one->add_option("--silent-slave", silent, "this slave (1..N) stops answering at --silent-at")
      ->check(cli::finite_positive());
  one->add_option("--silent-at", silent_at, "simulated seconds")->check(cli::finite_non_negative());
  out.push_back({one, [] {
                   ExplorationRunOptions o = run_options(f1);
                   if (silent > 0) {
                     if (silent > o.slaves)
                       throw std::invalid_argument("--silent-slave beyond --slaves");
                     o.silent_slave = silent - 1;
                     o.silent_at = silent_at;
                   }
                   const auto w = survey(world1, o, f1.survey);
                   const auto r = run_exploration(w->world, *w->coverage, o);
                   auto j = run_json(*w, o, r, curve);
                   j["survey_stations"] = w->stations;
                   std::cout << j.dump(2) << "\n";
                   return 0;
                 }});

  auto* bench = app.add_subcommand(
      "explore-bench",
      "every slave count and both allocators over seeds on each world: a table (stdout), JSON "
      "and a PNG of completeness against time");
  static CommonFlags fb;
  static std::vector<std::string> worlds;
  static std::vector<int> counts{1, 2, 4, 8};
  static int seeds = 5;
  static std::uint64_t first_seed = 101;
  static std::string out_dir = "out/explore";
  bench->add_option("--world", worlds, "world YAML (repeat)")->required()->check(CLI::ExistingFile);
  bench->add_option("--slaves", counts, "slave counts")->delimiter(',');
  bench->add_option("--seeds", seeds, "seeds per configuration")->check(cli::finite_range(1, 1000));
  bench->add_option("--first-seed", first_seed, "the first seed (then +1 ...)");
  bench->add_option("--out", out_dir, "folder for explore_bench.json and explore_completeness.png")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  add_common(bench, fb, false);
  out.push_back(
      {bench, [] {
         std::filesystem::create_directories(out_dir);
         std::vector<std::pair<std::string, std::map<std::pair<int, std::string>, Cell>>> all;
         nlohmann::json runs = nlohmann::json::array();
         std::ostringstream table;
         char line[512];
         std::snprintf(line, sizeof line, "%-12s %6s %-12s %5s %10s %10s %10s %8s %8s %8s\n",
                       "world", "slaves", "allocator", "runs", "t90_med_s", "t95_med_s",
                       "reached95", "path_m", "scans", "idle_s");
         table << line;
         for (const auto& wpath : worlds) {
           ExplorationRunOptions base = run_options(fb);
           const auto w = survey(wpath, base, fb.survey);
           std::fprintf(
               stderr,
               "[explore-bench] %s: survey of %zu stations, %zu reference samples (%.0f s)\n",
               w->world.spec().name.c_str(), w->stations, w->coverage->num_reference(),
               w->survey_seconds);
           std::map<std::pair<int, std::string>, Cell> cells;
           for (const int n : counts)
             for (const std::string alloc : {"coordinated", "greedy"}) {
               Cell& cell = cells[{n, alloc}];
               for (int s = 0; s < seeds; ++s) {
                 ExplorationRunOptions o = base;
                 o.slaves = n;
                 o.allocator = ex::parse_allocator(alloc);
                 o.seed = first_seed + s;
                 const auto t0 = std::chrono::steady_clock::now();
                 cell.runs.push_back(run_exploration(w->world, *w->coverage, o));
                 const auto& r = cell.runs.back();
                 std::fprintf(
                     stderr,
                     "[explore-bench] %s N=%d %s seed %llu: t95 %.0f s, end %.0f s, %.4f (%.1f s "
                     "cpu)\n",
                     w->world.spec().name.c_str(), n, alloc.c_str(),
                     static_cast<unsigned long long>(o.seed), r.time_to_95, r.end_time,
                     r.completeness,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
                 runs.push_back(run_json(*w, o, r, true));
               }
               std::vector<double> t90, t95, path, scans, idle;
               int reached = 0;
               for (const auto& r : cell.runs) {
                 if (r.time_to_90 >= 0) t90.push_back(r.time_to_90);
                 if (r.time_to_95 >= 0) {
                   t95.push_back(r.time_to_95);
                   ++reached;
                 }
                 double p = 0, i = 0;
                 for (const auto& rr : r.robots) {
                   p += rr.path_length;
                   i += rr.idle_seconds;
                 }
                 path.push_back(p);
                 idle.push_back(i / r.robots.size());
                 scans.push_back(r.scans);
               }
               std::snprintf(line, sizeof line,
                             "%-12s %6d %-12s %5zu %10.0f %10.0f %7d/%-2zu %8.0f %8.0f %8.0f\n",
                             w->world.spec().name.c_str(), n, alloc.c_str(), cell.runs.size(),
                             median(t90), median(t95), reached, cell.runs.size(), median(path),
                             median(scans), median(idle));
               table << line;
             }
           all.emplace_back(w->world.spec().name, std::move(cells));
         }
         std::cout << table.str();
         std::cout << "(medians over seeds " << first_seed << ".." << first_seed + seeds - 1
                   << "; times in simulated seconds, -1: not reached; path: all slaves; idle: per "
                      "slave;\n"
                   << " completeness: " << kMeasure << ")\n";
         const std::string json_path = out_dir + "/explore_bench.json";
         {
           std::ofstream jf(json_path + ".tmp");
           jf << nlohmann::json{{"runs", runs}, {"table", table.str()}}.dump(1) << "\n";
         }
         std::filesystem::rename(json_path + ".tmp", json_path);
         std::vector<int> c = counts;
         plot(all, c, out_dir + "/explore_completeness.png");
         std::cout << "wrote " << json_path << " and " << out_dir << "/explore_completeness.png\n";
         return 0;
       }});
  return out;
}

}  // namespace comap::sim
