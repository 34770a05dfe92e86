#include "dds/map_reply.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dds/bounded_string.h"

namespace comap::dds {

namespace {

template <typename Seq, typename T>
void point_to(Seq& seq, std::vector<T>& data) {
  seq._buffer = data.empty() ? nullptr : data.data();
  seq._length = seq._maximum = static_cast<std::uint32_t>(data.size());
  seq._release = false;
}

template <typename T, typename Seq>
std::vector<T> copy_out(const Seq& seq) {
  return std::vector<T>(seq._buffer, seq._buffer + seq._length);
}

}  // namespace

MapAnswer MapAnswer::error(const std::string& message) {
  MapAnswer a;
  a.ok = false;
  // Replaced, not thrown: an error text is often built from what a client sent.
  a.json = nlohmann::json{{"error", message}}.dump(-1, ' ', false,
                                                   nlohmann::json::error_handler_t::replace);
  return a;
}

void write_reply_chunks(const std::string& client_id, const std::string& request_id,
                        const MapAnswer& answer,
                        const std::function<void(const comap_msg_MapReply&)>& write) {
  const auto& vertices = answer.geometry.vertices;
  const auto& colours = answer.geometry.colours;
  const auto& triangles = answer.geometry.triangles;
  const std::size_t vertex_chunk = comap_msg_MAX_REPLY_POINTS;
  const std::size_t triangle_chunk = comap_msg_MAX_REPLY_TRIANGLES;
  const std::size_t chunks =
      std::max<std::size_t>({1, (vertices.size() + vertex_chunk - 1) / vertex_chunk,
                             (triangles.size() + triangle_chunk - 1) / triangle_chunk});
  std::vector<float> xyz;
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint32_t> tri;
  for (std::size_t c = 0; c < chunks; ++c) {
    xyz.clear();
    rgb.clear();
    tri.clear();
    const std::size_t v_end = std::min(vertices.size(), (c + 1) * vertex_chunk);
    for (std::size_t i = c * vertex_chunk; i < v_end; ++i) {
      xyz.insert(xyz.end(), {vertices[i].x(), vertices[i].y(), vertices[i].z()});
      if (!colours.empty()) rgb.insert(rgb.end(), colours[i].begin(), colours[i].end());
    }
    const std::size_t t_end = std::min(triangles.size(), (c + 1) * triangle_chunk);
    for (std::size_t i = c * triangle_chunk; i < t_end; ++i)
      tri.insert(tri.end(), triangles[i].begin(), triangles[i].end());
    comap_msg_MapReply reply{};
    copy_bounded(reply.client_id, client_id);
    copy_bounded(reply.request_id, request_id);
    reply.chunk_index = static_cast<std::uint32_t>(c);
    reply.chunk_count = static_cast<std::uint32_t>(chunks);
    reply.ok = answer.ok;
    reply.json = const_cast<char*>(answer.json.c_str());
    point_to(reply.points_xyz, xyz);
    point_to(reply.colours_rgb, rgb);
    point_to(reply.triangles, tri);
    write(reply);
  }
}

ReplyAssembler::ReplyAssembler(std::string client_id, std::string request_id)
    : client_id_(std::move(client_id)), request_id_(std::move(request_id)) {}

bool ReplyAssembler::add(const comap_msg_MapReply& reply) {
  if (client_id_ != reply.client_id || request_id_ != reply.request_id) return false;
  if (reply.chunk_count == 0 || reply.chunk_index >= reply.chunk_count ||
      (expected_ != 0 && reply.chunk_count != expected_))
    inconsistent_ = true;
  expected_ = std::max(expected_, reply.chunk_count);
  ok_ = reply.ok;
  json_ = reply.json ? reply.json : "";
  Chunk& chunk = chunks_[reply.chunk_index];
  chunk.xyz = copy_out<float>(reply.points_xyz);
  chunk.rgb = copy_out<std::uint8_t>(reply.colours_rgb);
  chunk.triangles = copy_out<std::uint32_t>(reply.triangles);
  return true;
}

MapAnswer ReplyAssembler::take() {
  if (!complete()) throw std::runtime_error("the master's reply is incomplete");
  if (inconsistent_) throw std::runtime_error("the master's reply chunks disagree");
  MapAnswer answer;
  answer.ok = ok_;
  answer.json = std::move(json_);
  mesh::Mesh& m = answer.geometry;
  for (const auto& [index, chunk] : chunks_) {
    for (std::size_t i = 0; i + 2 < chunk.xyz.size(); i += 3)
      m.vertices.emplace_back(chunk.xyz[i], chunk.xyz[i + 1], chunk.xyz[i + 2]);
    for (std::size_t i = 0; i + 2 < chunk.rgb.size(); i += 3)
      m.colours.push_back({chunk.rgb[i], chunk.rgb[i + 1], chunk.rgb[i + 2]});
    for (std::size_t i = 0; i + 2 < chunk.triangles.size(); i += 3)
      m.triangles.push_back({chunk.triangles[i], chunk.triangles[i + 1], chunk.triangles[i + 2]});
  }
  if (!m.is_consistent()) throw std::runtime_error("the master's mesh reply is inconsistent");
  chunks_.clear();
  return answer;
}

}  // namespace comap::dds
