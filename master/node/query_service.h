#pragma once
// Answers comap/map_request on threads of its own, off the ingest path: stats, boxes, point
// exports and landmark lists on the query thread; mesh exports, which re-triangulate every
// stored scan, on an export thread with a short queue (a request beyond it is refused with
// an error reply, never queued without bound). Replies go out on comap/map_reply keyed by
// the asking client, with a keep-last history per client (dds/qos.h): a client that does not
// read loses its own replies only, and no write waits for it. A request whose asker's reply
// reader this writer does not reach yet (discovery is still matching it, dds/matching.h) waits
// up to 5 s for it, so its reply is not written to nobody.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "dds/endpoints.h"
#include "dds/map_reply.h"
#include "dds/matching.h"
#include "dds/waitset.h"
#include "master_state.h"

namespace comap::master {

class QueryService {
 public:
  // `stats` gives the stats JSON (the node's view of all its parts).
  QueryService(const dds::Participant& participant, MasterState& state,
               std::function<nlohmann::json()> stats, std::size_t max_pending_exports);
  ~QueryService();  // stops and joins both threads

  void start();
  void stop();

 private:
  struct Pending {
    std::string client_id, request_id;
  };
  void serve();
  void export_meshes();
  void answer(const comap_msg_MapRequest& request);
  dds::MapAnswer answer_now(const comap_msg_MapRequest& request);
  dds::MapAnswer mesh_export(ScanStore& store);
  void reply(const std::string& client_id, const std::string& request_id,
             const dds::MapAnswer& answer);

  MasterState& state_;
  std::function<nlohmann::json()> stats_;
  std::size_t max_pending_exports_;
  dds::Reader<comap_msg_MapRequest> requests_;
  dds::Writer<comap_msg_MapReply> replies_;
  dds::WaitSet waitset_;
  std::thread query_thread_, export_thread_;
  std::mutex export_mutex_;
  std::condition_variable export_wake_;
  std::deque<Pending> exports_;
  // Requests whose asker is not reached yet: up to 5 s each, 64 at most (the query thread's).
  dds::HeldUntilMatched<comap_msg_MapRequest> unmatched_{std::chrono::seconds(5), 64};
  bool stopping_ = false;
};

}  // namespace comap::master
