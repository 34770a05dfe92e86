#pragma once
// A client of the master's map queries: one MapRequest on comap/map_request, its reply
// chunks gathered from comap/map_reply (map_reply.h). The client id is unique per call
// (process id and random bits), so the master keeps this client's replies apart.
#include "dds/map_reply.h"
#include "dds/participant.h"

namespace comap::dds {

// Sends `request` (its client and request ids are filled in) once a master is matched and
// waits for the whole answer. Throws std::runtime_error when no master answers within
// timeout_seconds or when the master refused (the answer's JSON names why).
MapAnswer ask_master(const DomainOptions& domain, comap_msg_MapRequest request,
                     double timeout_seconds);

}  // namespace comap::dds
