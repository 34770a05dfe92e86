#include "query_service.h"

#include <spdlog/spdlog.h>

#include <map>
#include <optional>

#include "dds/matching.h"
#include "dds/scan_convert.h"
#include "mesh_fusion.h"
#include "text/printable.h"

namespace comap::master {

namespace {

// The filter is the client's JSON; a bad one is answered with an error, not thrown further.
nlohmann::json parse_filter(const comap_msg_MapRequest& request) {
  const std::string text(request.filter, strnlen(request.filter, sizeof request.filter));
  if (text.empty()) return nlohmann::json::object();
  nlohmann::json filter = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!filter.is_object())
    throw std::invalid_argument("the request's filter is not a JSON object: " +
                                text::escape_for_display(text));
  return filter;
}

std::string dump(const nlohmann::json& j) {
  // Replace, never throw: every string in it was validated at the door, but a reply must not
  // depend on that.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

dds::MapAnswer json_answer(const nlohmann::json& j) {
  dds::MapAnswer a;
  a.json = dump(j);
  return a;
}

}  // namespace

QueryService::QueryService(const dds::Participant& participant, MasterState& state,
                           std::function<nlohmann::json()> stats, std::size_t max_pending_exports)
    : state_(state),
      stats_(std::move(stats)),
      max_pending_exports_(max_pending_exports),
      requests_(participant, dds::request_reader_qos()),
      replies_(participant, dds::reply_qos()),
      waitset_(participant) {
  waitset_.attach_data(requests_.get());
}

QueryService::~QueryService() { stop(); }

void QueryService::start() {
  query_thread_ = std::thread([this] { serve(); });
  export_thread_ = std::thread([this] { export_meshes(); });
}

void QueryService::stop() {
  {
    std::lock_guard<std::mutex> lock(export_mutex_);
    stopping_ = true;
  }
  export_wake_.notify_all();
  waitset_.wake();
  if (query_thread_.joinable()) query_thread_.join();
  if (export_thread_.joinable()) export_thread_.join();
}

void QueryService::serve() {
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(export_mutex_);
      if (stopping_) return;
    }
    try {
      waitset_.wait(unmatched_.empty() ? 0.5 : 0.05);
      const auto reaches = [&](const dds_guid_t& p) {
        return dds::reaches_participant(replies_.get(), p);
      };
      unmatched_.release_matched(reaches, [&](const comap_msg_MapRequest& r) { answer(r); });
      requests_.take_each(
          [&](const comap_msg_MapRequest& request, const dds_sample_info_t& info) {
            const auto asker = dds::participant_of_writer(requests_.get(), info.publication_handle);
            if (asker && !unmatched_.full() && !reaches(*asker)) {
              unmatched_.hold(request, *asker);
              return;
            }
            answer(request);
          },
          16);
    } catch (const std::exception& e) {
      // A DDS failure of one turn (e.g. a reply that could not be written) is logged; the
      // service goes on with the next request.
      spdlog::error("query service: {}", text::escape_for_display(e.what()));
    }
  }
}

void QueryService::answer(const comap_msg_MapRequest& request) {
  ++state_.counters.requests;
  const std::string client(request.client_id, strnlen(request.client_id, sizeof request.client_id));
  const std::string id(request.request_id, strnlen(request.request_id, sizeof request.request_id));
  dds::MapAnswer answer;
  try {
    if (request.query == comap_msg_QUERY_EXPORT && parse_filter(request).value("mesh", false)) {
      std::lock_guard<std::mutex> lock(export_mutex_);
      if (exports_.size() < max_pending_exports_) {
        exports_.push_back({client, id});
        export_wake_.notify_one();
        return;
      }
      ++state_.counters.exports_refused;
      answer = dds::MapAnswer::error("busy: " + std::to_string(exports_.size()) +
                                     " mesh exports are waiting; ask again later");
    } else {
      answer = answer_now(request);
    }
  } catch (const std::exception& e) {
    ++state_.counters.requests_failed;
    spdlog::warn("request {} of {} failed: {}", text::escape_for_display(id),
                 text::escape_for_display(client), text::escape_for_display(e.what()));
    answer = dds::MapAnswer::error(e.what());
  }
  reply(client, id, answer);
}

dds::MapAnswer QueryService::answer_now(const comap_msg_MapRequest& request) {
  switch (request.query) {
    case comap_msg_QUERY_STATS:
      return json_answer(stats_());
    case comap_msg_QUERY_BBOX: {
      const Eigen::Vector3f lo(request.min_corner[0], request.min_corner[1], request.min_corner[2]);
      const Eigen::Vector3f hi(request.max_corner[0], request.max_corner[1], request.max_corner[2]);
      if (!lo.allFinite() || !hi.allFinite() || (lo.array() > hi.array()).any())
        return dds::MapAnswer::error("bbox min must be finite and not exceed max on any axis");
      dds::MapAnswer a = json_answer(nlohmann::json::object());
      std::shared_lock<std::shared_mutex> lock(state_.map_mutex);
      a.geometry.vertices = state_.map.points_in_box(lo, hi);
      return a;
    }
    case comap_msg_QUERY_EXPORT: {
      dds::MapAnswer a = json_answer(nlohmann::json::object());
      std::shared_lock<std::shared_mutex> lock(state_.map_mutex);
      a.geometry.vertices = state_.map.points();
      return a;
    }
    case comap_msg_QUERY_LANDMARKS: {
      // {"class": "door", "near": [x, y, z], "radius": r}, every key optional.
      const nlohmann::json filter = parse_filter(request);
      std::optional<Eigen::Vector3d> near;
      if (filter.contains("near")) {
        const auto& p = filter.at("near");
        near = Eigen::Vector3d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
      }
      std::vector<map::LandmarkPatch> found;
      if (state_.landmarks)
        found = state_.landmarks->query(filter.value("class", std::string()), near,
                                        filter.value("radius", 0.0));
      return json_answer(landmarks::to_json(found));
    }
  }
  return dds::MapAnswer::error("unknown query kind " + std::to_string(request.query));
}

void QueryService::export_meshes() {
  std::optional<ScanStore> store;  // this thread's own connection, opened on first use
  std::uint64_t generation = 0;    // state_.store_generation when it was opened
  for (;;) {
    Pending job;
    {
      std::unique_lock<std::mutex> lock(export_mutex_);
      export_wake_.wait(lock, [&] { return stopping_ || !exports_.empty(); });
      if (stopping_) return;
      job = exports_.front();
    }
    dds::MapAnswer answer;
    try {
      // Opened again after the ingest did (master_state.h): else it would answer from the
      // last view of a failed mount.
      const std::uint64_t now_generation = state_.store_generation.load();
      if (!store || generation != now_generation) {
        store.reset();
        store.emplace(state_.store_path);
        generation = now_generation;
      }
      answer = mesh_export(*store);
    } catch (const std::exception& e) {
      ++state_.counters.requests_failed;
      spdlog::error("mesh export for {} failed: {}", text::escape_for_display(job.client_id),
                    text::escape_for_display(e.what()));
      answer = dds::MapAnswer::error(std::string("mesh export failed: ") + e.what());
    }
    reply(job.client_id, job.request_id, answer);
    std::lock_guard<std::mutex> lock(export_mutex_);
    exports_.pop_front();
  }
}

// The fused mesh is rebuilt from the store: each scan's mesh comes from its range image and
// the slave's triangulation parameters, placed at the pose the map fused it with (the stored
// optimized pose, else the pose its slave sent), so nothing but the scans is kept.
dds::MapAnswer QueryService::mesh_export(ScanStore& store) {
  MeshFusion fusion;
  std::size_t without_recipe = 0;
  const ScanStore::PoseMap fused_poses = store.pose_map();
  store.for_each([&](const StoredScan& stored) {
    scan::ScanRecord scan = dds::scan_from_cdr(stored.payload);
    if (const auto it = fused_poses.find({stored.robot_id, stored.seq}); it != fused_poses.end())
      scan.T_world_robot = it->second;
    if (!fusion.add(scan)) ++without_recipe;
  });
  dds::MapAnswer a;
  a.geometry = fusion.mesh();
  a.geometry.normals.clear();  // not sent: the wire carries positions, colours, triangles
  a.json = dump({{"scans", fusion.scans()},
                 {"scans_without_mesh", without_recipe},
                 {"vertices", a.geometry.vertices.size()},
                 {"triangles", a.geometry.triangles.size()}});
  return a;
}

void QueryService::reply(const std::string& client_id, const std::string& request_id,
                         const dds::MapAnswer& answer) {
  dds::write_reply_chunks(client_id, request_id, answer, [&](const comap_msg_MapReply& r) {
    if (!replies_.try_write(r)) ++state_.counters.replies_timed_out;
  });
}

}  // namespace comap::master
