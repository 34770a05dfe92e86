// comap-master: receives scans, validates, stores durably, acknowledges, fuses them into the
// global voxel map and answers map queries. Wiring only; the cores live in master/lib.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "dds/bounded_string.h"
#include "dds/cdr.h"
#include "dds/cdr_log.h"
#include "dds/cli_options.h"
#include "dds/endpoints.h"
#include "dds/large_samples.h"
#include "dds/scan_convert.h"
#include "dds/shutdown.h"
#include "dds/waitset.h"
#include "eval_landmarks_command.h"
#include "fleet_config.h"
#include "landmark_evaluation.h"
#include "landmark_mapper.h"
#include "landmarks/landmark_knowledge_io.h"
#include "map_report.h"
#include "mesh_fusion.h"
#include "scan_ingest.h"
#include "scenario.h"
#include "stereo_renderer.h"

namespace {

using namespace comap;

std::int64_t wall_ns() { return to_nanoseconds(comap::now()); }

// Publish-to-fused latency of the recent scans, for stats and benchmarks.
class LatencyWindow {
 public:
  void add(double seconds) {
    if (samples_.size() == kWindow) samples_.pop_front();
    samples_.push_back(seconds);
  }
  nlohmann::json summary() const {
    if (samples_.empty()) return nullptr;
    std::vector<double> s(samples_.begin(), samples_.end());
    std::sort(s.begin(), s.end());
    auto at = [&](double q) {
      return s[std::min(s.size() - 1, static_cast<std::size_t>(q * s.size()))];
    };
    return {{"count", s.size()},
            {"p50_ms", at(0.5) * 1e3},
            {"p99_ms", at(0.99) * 1e3},
            {"max_ms", s.back() * 1e3}};
  }

 private:
  static constexpr std::size_t kWindow = 10000;
  std::deque<double> samples_;
};

// The master's stereo frames, one at a time; nullopt when the stream ends.
using StereoSource = std::function<std::optional<master::landmarks::StereoInput>()>;

StereoSource simulated_stereo(const std::string& scenario_path, int frames, std::uint64_t seed,
                              double rate_hz) {
  auto world =
      std::make_shared<sim::World>(sim::load_scenario_world(sim::load_scenario(scenario_path)));
  auto rig = std::make_shared<sim::StereoRig>();
  auto poses = std::make_shared<std::vector<Eigen::Isometry3d>>(
      sim::landmark_survey_poses(*world, frames, seed));
  auto next = std::make_shared<std::size_t>(0);
  auto due =
      std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [=]() -> std::optional<master::landmarks::StereoInput> {
    if (*next >= poses->size()) return std::nullopt;
    if (rate_hz > 0) {
      std::this_thread::sleep_until(*due);
      *due += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(1.0 / rate_hz));
    }
    const std::size_t i = (*next)++;
    sim::RenderOptions options;
    options.lighting = i % 2 ? sim::Lighting::night : sim::Lighting::day;
    auto input =
        sim::to_input(sim::render_stereo(*world, *rig, (*poses)[i], options, seed + i), *rig);
    input.stamp_ns = wall_ns();
    return input;
  };
}

StereoSource logged_stereo(const std::string& path) {
  auto reader = std::make_shared<dds::CdrLogReader<comap_msg_StereoFrame>>(path);
  return [reader]() -> std::optional<master::landmarks::StereoInput> {
    auto msg = reader->next();
    if (!msg) return std::nullopt;
    auto image = [](const comap_msg_Image& im) {
      if (std::string(im.encoding) != "bgr8" || im.data._length != 3u * im.width * im.height)
        throw std::runtime_error("stereo log: image is not bgr8 of its stated size");
      return cv::Mat(im.height, im.width, CV_8UC3, im.data._buffer).clone();
    };
    master::landmarks::StereoInput input;
    input.left = image(msg->left);
    input.right = image(msg->right);
    input.camera.fx = msg->fx;
    input.camera.fy = msg->fy;
    input.camera.cx = msg->cx;
    input.camera.cy = msg->cy;
    input.camera.baseline = msg->baseline;
    input.camera.width = msg->left.width;
    input.camera.height = msg->left.height;
    input.T_world_left = dds::from_wire(msg->T_world_left);
    input.stamp_ns = msg->stamp;
    return input;
  };
}

class Master {
 public:
  using Decode = std::function<scan::ScanRecord(const std::vector<std::uint8_t>&)>;
  Master(const dds::DomainOptions& domain, master::ScanStore& store, master::ScanIngest& ingest,
         map::VoxelMap& map, Decode decode)
      : participant_(domain),
        scans_(participant_, dds::scan_qos()),
        acks_(participant_, dds::reliable_qos()),
        requests_(participant_, dds::reliable_qos()),
        replies_(participant_, dds::reliable_qos()),
        status_(participant_, dds::status_qos()),
        landmark_writer_(participant_, dds::latched_qos()),
        waitset_(participant_),
        store_(store),
        ingest_(ingest),
        map_(map),
        decode_(std::move(decode)) {
    waitset_.attach_data(scans_.get());
    waitset_.attach_data(requests_.get());
    waitset_.attach_data(status_.get());
  }

  ~Master() {
    stop_stereo_ = true;
    if (stereo_thread_.joinable()) stereo_thread_.join();
  }

  // Runs the landmark extractor on the master's stereo stream on a thread of its own; each
  // changed landmark is published on comap/landmarks.
  void start_stereo(std::unique_ptr<master::LandmarkMapper> mapper, StereoSource source) {
    landmarks_ = std::move(mapper);
    stereo_thread_ = std::thread([this, source = std::move(source)]() mutable {
      try {
        std::uint64_t frames = 0;
        while (!stop_stereo_) {
          auto frame = source();
          if (!frame) break;
          for (const auto& patch : landmarks_->process(*frame)) publish(patch);
          ++frames;
        }
        spdlog::info("stereo: {} frames, {}", frames, landmarks_->stats().dump());
      } catch (const std::exception& e) {
        spdlog::error("stereo landmark extraction stopped: {}", e.what());
      }
    });
  }

  void run(dds::ShutdownSignal& shutdown) {
    const auto wake_on_shutdown = shutdown.on_request([this] { waitset_.wake(); });
    auto last_report = std::chrono::steady_clock::now();
    while (!shutdown.requested()) {
      waitset_.wait(1.0);
      while (ingest_available() > 0) {
      }
      answer_requests();
      take_status();
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::seconds(5)) {
        last_report = now;
        spdlog::info("map: {} scans, {} voxels, {} rejected", ingest_.scans_fused(), map_.size(),
                     rejected_total_);
      }
    }
  }

 private:
  int ingest_available() {
    std::vector<master::IncomingScan> batch;
    std::vector<std::int64_t> published_ns;
    scans_.take_each(
        [&](const comap_msg_Scan& msg, const dds_sample_info_t& info) {
          master::IncomingScan in;
          in.record = dds::from_wire(msg);
          in.payload = dds::encode_cdr(&msg, &comap_msg_Scan_desc);
          batch.push_back(std::move(in));
          published_ns.push_back(info.source_timestamp);
        },
        kBatch);
    if (batch.empty()) return 0;
    std::vector<master::IngestOutcome> outcomes;
    for (int attempt = 1;; ++attempt) {
      try {
        outcomes = ingest_.ingest(batch);  // a copy: a failed attempt can be retried
        break;
      } catch (const master::StoreError& e) {
        // Nothing was stored or acknowledged; slaves keep the scans until acknowledged.
        spdlog::error("storing {} scans failed (attempt {}): {}", batch.size(), attempt, e.what());
        if (attempt == 5) throw;
        std::this_thread::sleep_for(std::chrono::milliseconds(200 * attempt));
      }
    }
    const std::int64_t fused_ns = wall_ns();
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      const auto& o = outcomes[i];
      comap_msg_ScanAck ack{};
      dds::copy_bounded(ack.robot_id, o.robot_id);
      ack.seq = o.seq;
      switch (o.status) {
        case scan::AckStatus::stored:
          ack.status = comap_msg_ACK_STORED;
          latency_.add((fused_ns - published_ns[i]) * 1e-9);
          break;
        case scan::AckStatus::duplicate:
          ack.status = comap_msg_ACK_DUPLICATE;
          break;
        case scan::AckStatus::rejected:
          ack.status = comap_msg_ACK_REJECTED;
          dds::copy_bounded(ack.reason, o.reason + ": " + o.detail);
          ++rejected_total_;
          spdlog::warn("rejected scan {}#{}: {} ({})", o.robot_id, o.seq, o.reason, o.detail);
          break;
      }
      acks_.write(ack);
    }
    return static_cast<int>(batch.size());
  }

  // The slaves' heartbeats, kept for stats: what each slave last said and when.
  void take_status() {
    status_.take_each([&](const comap_msg_SlaveStatus& s, const dds_sample_info_t&) {
      static const char* const states[] = {"idle",      "driving", "scanning",
                                           "replaying", "done",    "fault"};
      const auto state = static_cast<unsigned>(s.state) < 6 ? states[s.state] : "unknown";
      slaves_[s.robot_id] = {{"state", state},
                             {"scans_sent", s.scans_sent},
                             {"scans_pending", s.scans_pending},
                             {"battery", s.battery},
                             {"position",
                              {s.T_world_robot.translation[0], s.T_world_robot.translation[1],
                               s.T_world_robot.translation[2]}},
                             {"stamp_ns", s.stamp}};
    });
  }

  void answer_requests() {
    requests_.take_each([&](const comap_msg_MapRequest& request, const dds_sample_info_t&) {
      try {
        answer(request);
      } catch (const std::exception& e) {
        spdlog::error("answering request {} failed: {}", request.request_id, e.what());
        reply_error(request.request_id, e.what());
      }
    });
  }

  void answer(const comap_msg_MapRequest& request) {
    switch (request.query) {
      case comap_msg_QUERY_STATS: {
        nlohmann::json stats =
            master::map_stats(map_, ingest_.scans_per_robot(), store_.rejections());
        stats["latency_publish_to_fused"] = latency_.summary();
        stats["store"] = store_.path();
        stats["slaves"] = slaves_;
        stats["scan_features_per_class"] = ingest_.features_per_class();
        stats["landmarks"] = landmarks_ ? landmarks_->stats() : nlohmann::json(nullptr);
        reply(request.request_id, stats.dump(), {});
        return;
      }
      case comap_msg_QUERY_BBOX: {
        const Eigen::Vector3f lo(request.min_corner[0], request.min_corner[1],
                                 request.min_corner[2]);
        const Eigen::Vector3f hi(request.max_corner[0], request.max_corner[1],
                                 request.max_corner[2]);
        if ((lo.array() > hi.array()).any())
          return reply_error(request.request_id, "bbox min must not exceed max on any axis");
        reply(request.request_id, "{}", map_.points_in_box(lo, hi));
        return;
      }
      case comap_msg_QUERY_EXPORT: {
        const auto filter = nlohmann::json::parse(request.filter[0] ? request.filter : "{}");
        if (filter.value("mesh", false)) return reply_mesh(request.request_id);
        reply(request.request_id, "{}", map_.points());
        return;
      }
      case comap_msg_QUERY_LANDMARKS: {
        // {"class": "door", "near": [x, y, z], "radius": r}, every key optional.
        const auto filter = nlohmann::json::parse(request.filter[0] ? request.filter : "{}");
        std::optional<Eigen::Vector3d> near;
        if (filter.contains("near")) {
          const auto& p = filter.at("near");
          near =
              Eigen::Vector3d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
        }
        std::vector<master::landmarks::LandmarkPatch> found;
        if (landmarks_)
          found = landmarks_->query(filter.value("class", std::string()), near,
                                    filter.value("radius", 0.0));
        reply(request.request_id, master::landmarks::to_json(found).dump(), {});
        return;
      }
    }
    reply_error(request.request_id, "unknown query kind " + std::to_string(request.query));
  }

  // The fused mesh is rebuilt from the store on request: each scan's mesh comes from its range
  // image and the slave's triangulation parameters, so nothing but the scans is kept.
  void reply_mesh(const char* request_id) {
    master::MeshFusion fusion;
    std::size_t without_recipe = 0;
    store_.for_each([&](const master::StoredScan& stored) {
      if (!fusion.add(decode_(stored.payload))) ++without_recipe;
    });
    const mesh::Mesh& m = fusion.mesh();
    const std::string json = nlohmann::json{
        {"scans", fusion.scans()},
        {"scans_without_mesh", without_recipe},
        {"vertices", m.vertices.size()},
        {"triangles",
         m.triangles.size()}}.dump();
    send_chunks(request_id, json, m.vertices, &m.colours, &m.triangles);
  }

  // One reply in as many chunks as the IDL bounds need: vertex chunk k carries vertices
  // [k * MAX_REPLY_POINTS, ...) and their colours, triangle chunk k the triangles
  // [k * MAX_REPLY_TRIANGLES, ...), whose indices count over all chunks' vertices.
  void send_chunks(const char* request_id, const std::string& json,
                   const std::vector<Eigen::Vector3f>& vertices,
                   const std::vector<std::array<std::uint8_t, 3>>* colours,
                   const std::vector<std::array<std::uint32_t, 3>>* triangles) {
    const std::size_t vertex_chunk = comap_msg_MAX_REPLY_POINTS;
    const std::size_t triangle_chunk = comap_msg_MAX_REPLY_TRIANGLES;
    const std::size_t n_triangles = triangles ? triangles->size() : 0;
    const std::size_t chunks =
        std::max<std::size_t>({1, (vertices.size() + vertex_chunk - 1) / vertex_chunk,
                               (n_triangles + triangle_chunk - 1) / triangle_chunk});
    std::vector<float> xyz;
    std::vector<std::uint8_t> rgb;
    std::vector<std::uint32_t> tri;
    for (std::size_t c = 0; c < chunks; ++c) {
      xyz.clear();
      rgb.clear();
      tri.clear();
      for (std::size_t i = c * vertex_chunk; i < std::min(vertices.size(), (c + 1) * vertex_chunk);
           ++i) {
        xyz.insert(xyz.end(), {vertices[i].x(), vertices[i].y(), vertices[i].z()});
        if (colours) rgb.insert(rgb.end(), (*colours)[i].begin(), (*colours)[i].end());
      }
      for (std::size_t i = c * triangle_chunk; i < std::min(n_triangles, (c + 1) * triangle_chunk);
           ++i)
        tri.insert(tri.end(), (*triangles)[i].begin(), (*triangles)[i].end());
      comap_msg_MapReply reply{};
      dds::copy_bounded(reply.request_id, request_id);
      reply.chunk_index = static_cast<std::uint32_t>(c);
      reply.chunk_count = static_cast<std::uint32_t>(chunks);
      reply.ok = true;
      reply.json = const_cast<char*>(json.c_str());
      point_to(reply.points_xyz, xyz);
      point_to(reply.colours_rgb, rgb);
      point_to(reply.triangles, tri);
      replies_.write(reply);
    }
  }

  template <typename Seq, typename T>
  static void point_to(Seq& seq, std::vector<T>& data) {
    seq._buffer = data.empty() ? nullptr : data.data();
    seq._length = seq._maximum = static_cast<std::uint32_t>(data.size());
    seq._release = false;
  }

  void reply_error(const char* request_id, const std::string& message) {
    comap_msg_MapReply reply{};
    dds::copy_bounded(reply.request_id, request_id);
    reply.chunk_count = 1;
    reply.ok = false;
    const std::string json = nlohmann::json{{"error", message}}.dump();
    reply.json = const_cast<char*>(json.c_str());
    replies_.write(reply);
  }

  void reply(const char* request_id, const std::string& json,
             const std::vector<Eigen::Vector3f>& points) {
    send_chunks(request_id, json, points, nullptr, nullptr);
  }

  void publish(const master::landmarks::LandmarkPatch& p) {
    comap_msg_Landmark msg{};
    msg.landmark_id = p.id;
    dds::copy_bounded(msg.landmark_class, p.landmark_class);
    msg.stamp = p.last_seen_ns;
    for (int i = 0; i < 3; ++i) {
      msg.centre[i] = p.position[i];
      msg.normal[i] = p.normal[i];
      msg.colour_rgb[i] = p.colour_rgb[i];
    }
    for (int c = 0; c < 4; ++c)
      for (int i = 0; i < 3; ++i) msg.corners[3 * c + i] = p.corners[c][i];
    msg.size[0] = p.size.x();
    msg.size[1] = p.size.y();
    msg.visibility = static_cast<float>(p.visibility);
    msg.observations = p.observations;
    landmark_writer_.write(msg);
  }

  std::atomic<bool> stop_stereo_{false};
  static constexpr std::size_t kBatch = 32;
  dds::Participant participant_;
  dds::Reader<comap_msg_Scan> scans_;
  dds::Writer<comap_msg_ScanAck> acks_;
  dds::Reader<comap_msg_MapRequest> requests_;
  dds::Writer<comap_msg_MapReply> replies_;
  dds::Reader<comap_msg_SlaveStatus> status_;
  dds::Writer<comap_msg_Landmark> landmark_writer_;
  dds::WaitSet waitset_;
  master::ScanStore& store_;
  master::ScanIngest& ingest_;
  map::VoxelMap& map_;
  Decode decode_;
  LatencyWindow latency_;
  // The landmark map from the master's own stereo camera (filled by the stereo thread).
  std::unique_ptr<master::LandmarkMapper> landmarks_;
  std::thread stereo_thread_;
  nlohmann::json slaves_ = nlohmann::json::object();
  std::uint64_t rejected_total_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  dds::ShutdownSignal shutdown;  // first: every later thread inherits the blocked signals
  dds::tune_allocator_for_large_samples();
  CLI::App app{"comap-master: registers and fuses the slaves' scans into the global map"};
  dds::DomainOptions domain;
  std::string store_path = "comap-master.db", fleet_path;
  double voxel_size = 0;
  dds::add_domain_options(app, domain);
  app.add_option("--store", store_path, "durable scan store (SQLite file)");
  app.add_option("--fleet", fleet_path, "fleet config: the robots allowed to send scans")
      ->check(CLI::ExistingFile);
  app.add_option("--voxel-size", voxel_size, "map voxel size in metres (default: from range noise)")
      ->check(CLI::PositiveNumber);
  bool check_config = false;
  app.add_flag("--check-config", check_config,
               "load the fleet config and DDS profile, join the domain, print them and exit");
  std::string stereo_sim, stereo_log,
      knowledge_path = COMAP_SOURCE_ROOT "/master/models/landmarks.yaml";
  int stereo_frames = 40;
  std::uint64_t stereo_seed = 7;
  double stereo_rate = 0;
  app.add_option("--stereo-sim", stereo_sim,
                 "landmarks from the simulated stereo camera in this scenario's world")
      ->check(CLI::ExistingFile);
  app.add_option("--stereo-log", stereo_log, "landmarks from a logged stereo stream (MCAP)")
      ->check(CLI::ExistingFile);
  app.add_option("--stereo-frames", stereo_frames, "frames of the simulated stereo stream")
      ->check(CLI::PositiveNumber);
  app.add_option("--stereo-seed", stereo_seed, "survey poses and noise of the simulated stream");
  app.add_option("--stereo-rate", stereo_rate, "frames per second (default: as fast as it runs)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--knowledge", knowledge_path, "the learned landmark models (comap-master learn)");

  // comap-master learn: the learning phase on labelled sim frames.
  auto* learn = app.add_subcommand("learn", "learn the landmark models from labelled sim frames");
  std::string learn_scenario = COMAP_SOURCE_ROOT "/sim/scenarios/office.yaml",
              learn_out = "knowledge.yaml";
  int learn_frames = 48;
  learn->add_option("--scenario", learn_scenario, "scenario whose world is rendered")
      ->check(CLI::ExistingFile);
  learn->add_option("--frames", learn_frames, "labelled frames")->check(CLI::PositiveNumber);
  learn->add_option("--out", learn_out, "knowledge file to write (YAML)");
  // comap-master eval-landmarks: precision/recall, errors and speed on sim frames.
  auto* eval =
      app.add_subcommand("eval-landmarks", "evaluate the landmark extractor on sim frames");
  int eval_frames = 40;
  std::uint64_t eval_seed = 1;
  eval->add_option("--frames", eval_frames, "frames (half day, half night)")
      ->check(CLI::PositiveNumber);
  eval->add_option("--seed", eval_seed, "poses and noise");
  eval->add_option("--scenario", learn_scenario, "scenario whose world is rendered")
      ->check(CLI::ExistingFile);
  std::string eval_dump;
  eval->add_option("--dump-errors", eval_dump,
                   "folder: write every frame with a miss or a false positive as a PNG");
  CLI11_PARSE(app, argc, argv);

  try {
    if (learn->parsed()) {
      const sim::World world = sim::load_scenario_world(sim::load_scenario(learn_scenario));
      sim::SimLearningOptions options;
      options.frames = learn_frames;
      int used = 0;
      const auto knowledge = sim::learn_from_sim(world, options, &used);
      master::landmarks::save_knowledge(knowledge, learn_out);
      std::cout << nlohmann::json{{"out", learn_out},
                                  {"frames", learn_frames},
                                  {"examples", used},
                                  {"classes", knowledge.classes.size()}}
                       .dump()
                << "\n";
      return 0;
    }
    if (eval->parsed()) {
      const auto scenario = sim::load_scenario(learn_scenario);
      return sim::run_eval_landmarks(
          eval_frames, eval_seed, scenario.world_path,
          std::filesystem::exists(knowledge_path) ? knowledge_path : std::string(), eval_dump,
          std::cout);
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }

  try {
    master::ValidationLimits limits;
    double range_noise = 0.005;
    if (!fleet_path.empty()) {
      const auto fleet = master::load_fleet_config(fleet_path);
      for (const auto& robot : fleet.robots) limits.allowed_robots.insert(robot.id);
      range_noise = fleet.range_noise;
      spdlog::info("fleet '{}': {} robots", fleet.name, fleet.robots.size());
    } else {
      spdlog::warn("no --fleet given: scans from any well-formed robot id are accepted");
    }
    if (voxel_size <= 0) voxel_size = map::VoxelMap::voxel_size_for(range_noise);
    if (check_config) {
      dds::Participant participant(domain);
      std::printf("{\"ok\": true, \"domain\": %d, \"robots\": %zu, \"voxel_size\": %.4f}\n",
                  static_cast<int>(domain.domain_id), limits.allowed_robots.size(), voxel_size);
      return 0;
    }
    master::ScanStore store(store_path);
    map::VoxelMap map(voxel_size);
    master::ScanIngest ingest(store, limits, map);
    const auto decode = [](const std::vector<std::uint8_t>& payload) {
      auto msg = dds::decode_cdr_as<comap_msg_Scan>(payload, &comap_msg_Scan_desc);
      return dds::from_wire(*msg);
    };
    const auto reloaded = ingest.reload(decode);
    spdlog::info("store {}: {} scans reloaded, {} voxels (voxel size {:.3f} m)", store_path,
                 reloaded, map.size(), voxel_size);
    Master master(domain, store, ingest, map, decode);
    if (!stereo_sim.empty() || !stereo_log.empty()) {
      master::landmarks::LandmarkKnowledge knowledge;
      if (std::filesystem::exists(knowledge_path)) {
        knowledge = master::landmarks::load_knowledge(knowledge_path);
      } else if (!stereo_sim.empty()) {
        spdlog::warn("no knowledge file {}: learning the landmark models from sim frames",
                     knowledge_path);
        knowledge =
            sim::learn_from_sim(sim::load_scenario_world(sim::load_scenario(stereo_sim)), {});
      } else {
        throw std::runtime_error("--stereo-log needs --knowledge (comap-master learn writes one)");
      }
      auto mapper = std::make_unique<master::LandmarkMapper>(
          master::landmarks::LandmarkExtractor(std::move(knowledge)));
      master.start_stereo(std::move(mapper), stereo_sim.empty()
                                                 ? logged_stereo(stereo_log)
                                                 : simulated_stereo(stereo_sim, stereo_frames,
                                                                    stereo_seed, stereo_rate));
      spdlog::info("landmarks from {}",
                   stereo_sim.empty() ? stereo_log : "the simulated stereo camera");
    }
    spdlog::info("listening on domain {}", domain.domain_id);
    master.run(shutdown);
    spdlog::info("shutting down: {} scans fused, {} voxels", ingest.scans_fused(), map.size());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
