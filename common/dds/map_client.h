#pragma once
// A client of the master's map queries: one MapRequest on comap/map_request, its reply
// chunks gathered from comap/map_reply (map_reply.h). The client id is unique per call
// (process id and random bits), so the master keeps this client's replies apart.
#include <memory>

#include "dds/map_reply.h"
#include "dds/participant.h"

namespace comap::dds {

// One client, several requests (one participant; discovery once).
class MapClient {
 public:
  explicit MapClient(const DomainOptions& domain);
  ~MapClient();
  MapClient(const MapClient&) = delete;
  MapClient& operator=(const MapClient&) = delete;

  // As ask_master, within `timeout_seconds` from now.
  MapAnswer ask(comap_msg_MapRequest request, double timeout_seconds);
  // Asks for stats until the master says its mapping backlog is empty (every scan it has
  // acknowledged is in the map) and returns those stats; throws std::runtime_error when
  // that does not happen within timeout_seconds. A master that reports no backlog counts as
  // settled.
  MapAnswer settled_stats(double timeout_seconds);

 private:
  struct Endpoints;
  DomainOptions domain_;
  std::unique_ptr<Endpoints> endpoints_;
};

// Sends `request` (its client and request ids are filled in) once a master is matched and
// waits for the whole answer. Throws std::runtime_error when no master answers within
// timeout_seconds or when the master refused (the answer's JSON names why).
MapAnswer ask_master(const DomainOptions& domain, comap_msg_MapRequest request,
                     double timeout_seconds);

}  // namespace comap::dds
