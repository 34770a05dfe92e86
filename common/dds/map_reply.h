#pragma once
// The master's answer to one MapRequest, and how it travels: one MapReply sample per chunk,
// as many chunks as the IDL bounds need. Vertex chunk k carries vertices
// [k * MAX_REPLY_POINTS, ...) and their colours, triangle chunk k the triangles
// [k * MAX_REPLY_TRIANGLES, ...), whose indices count over all chunks' vertices; every chunk
// carries the JSON. The master writes with write_reply_chunks; a client collects the chunks
// of its request with a ReplyAssembler.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "map.h"
#include "mesh/mesh.h"

namespace comap::dds {

struct MapAnswer {
  bool ok = true;
  std::string json;  // stats, landmark list, export summary, or {"error": ...}
  // Points (exports, boxes) in geometry.vertices; mesh exports add colours and triangles.
  mesh::Mesh geometry;

  static MapAnswer error(const std::string& message);
};

// Calls `write` once per chunk, in order; the sample's buffers are valid only during the call.
void write_reply_chunks(const std::string& client_id, const std::string& request_id,
                        const MapAnswer& answer,
                        const std::function<void(const comap_msg_MapReply&)>& write);

// Gathers the chunks of one request from the replies a client reads (others are ignored).
class ReplyAssembler {
 public:
  ReplyAssembler(std::string client_id, std::string request_id);
  // Takes the chunk when it belongs to this request; returns whether it did.
  bool add(const comap_msg_MapReply& reply);
  bool complete() const { return expected_ > 0 && chunks_.size() == expected_; }
  // The answer in chunk order; throws std::runtime_error when chunks disagree (a count that
  // changed, indices beyond the vertices) or before complete().
  MapAnswer take();

 private:
  struct Chunk {
    std::vector<float> xyz;
    std::vector<std::uint8_t> rgb;
    std::vector<std::uint32_t> triangles;
  };
  std::string client_id_, request_id_;
  std::uint32_t expected_ = 0;
  bool ok_ = true, inconsistent_ = false;
  std::string json_;
  std::map<std::uint32_t, Chunk> chunks_;
};

}  // namespace comap::dds
