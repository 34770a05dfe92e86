// comap-query: asks the master about the fused map over DDS (MapRequest/MapReply), so it works
// from any host on the domain.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "cloud/cloud_io.h"
#include "dds/cli_options.h"
#include "dds/endpoints.h"
#include "dds/waitset.h"
#include "mesh/mesh_io.h"

namespace {

using namespace comap;
using Steady = std::chrono::steady_clock;

struct Answer {
  bool ok = false;
  std::string json;
  std::vector<Eigen::Vector3f> points;
  mesh::Mesh mesh;  // mesh exports: vertices with colours and triangles
};

std::string new_request_id() {
  std::random_device rd;
  char id[64];
  std::snprintf(id, sizeof id, "%d-%08x%08x", static_cast<int>(getpid()), rd(), rd());
  return id;
}

Answer ask(const dds::DomainOptions& domain, comap_msg_MapRequest request, double timeout_s) {
  dds::Participant participant(domain);
  dds::Writer<comap_msg_MapRequest> requests(participant, dds::reliable_qos());
  dds::Reader<comap_msg_MapReply> replies(participant, dds::reliable_qos());
  dds::WaitSet waitset(participant);
  waitset.attach_data(replies.get());
  const auto deadline = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                            std::chrono::duration<double>(timeout_s));
  // Requests are volatile: wait until a master's reader and our reply reader are matched.
  while (requests.matched_readers() == 0 || replies.matched_writers() == 0) {
    if (Steady::now() > deadline)
      throw std::runtime_error("no comap-master answered on domain " +
                               std::to_string(domain.domain_id) + " within the timeout");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string id = new_request_id();
  std::snprintf(request.request_id, sizeof request.request_id, "%s", id.c_str());
  requests.write(request);
  struct Chunk {
    std::vector<float> xyz;
    std::vector<std::uint8_t> rgb;
    std::vector<std::uint32_t> triangles;
  };
  std::map<std::uint32_t, Chunk> chunks;
  std::uint32_t expected = 0;
  Answer answer;
  while (expected == 0 || chunks.size() < expected) {
    if (Steady::now() > deadline) throw std::runtime_error("the master did not answer in time");
    waitset.wait(0.2);
    replies.take_each([&](const comap_msg_MapReply& reply, const dds_sample_info_t&) {
      if (id != reply.request_id) return;
      expected = reply.chunk_count;
      answer.ok = reply.ok;
      answer.json = reply.json ? reply.json : "";
      Chunk& chunk = chunks[reply.chunk_index];
      chunk.xyz.assign(reply.points_xyz._buffer,
                       reply.points_xyz._buffer + reply.points_xyz._length);
      chunk.rgb.assign(reply.colours_rgb._buffer,
                       reply.colours_rgb._buffer + reply.colours_rgb._length);
      chunk.triangles.assign(reply.triangles._buffer,
                             reply.triangles._buffer + reply.triangles._length);
    });
  }
  for (const auto& [index, chunk] : chunks) {
    for (std::size_t i = 0; i + 2 < chunk.xyz.size(); i += 3)
      answer.points.emplace_back(chunk.xyz[i], chunk.xyz[i + 1], chunk.xyz[i + 2]);
    for (std::size_t i = 0; i + 2 < chunk.rgb.size(); i += 3)
      answer.mesh.colours.push_back({chunk.rgb[i], chunk.rgb[i + 1], chunk.rgb[i + 2]});
    for (std::size_t i = 0; i + 2 < chunk.triangles.size(); i += 3)
      answer.mesh.triangles.push_back(
          {chunk.triangles[i], chunk.triangles[i + 1], chunk.triangles[i + 2]});
  }
  return answer;
}

int finish_mesh(Answer& answer, const std::string& out) {
  if (!answer.ok) {
    std::fprintf(stderr, "comap-query: master refused: %s\n", answer.json.c_str());
    return 1;
  }
  answer.mesh.vertices = std::move(answer.points);
  if (!answer.mesh.is_consistent())
    throw std::runtime_error("the master's mesh reply is inconsistent (chunks lost or mixed)");
  const bool obj = out.size() > 4 &&
                   (out.substr(out.size() - 4) == ".obj" || out.substr(out.size() - 4) == ".OBJ");
  if (obj)
    mesh::write_obj_file(out, answer.mesh);
  else
    mesh::write_ply_file(out, answer.mesh);
  auto info = nlohmann::json::parse(answer.json);
  info["out"] = out;
  std::cout << info.dump() << "\n";
  return 0;
}

int finish(const Answer& answer, const std::string& out) {
  if (!answer.ok) {
    std::fprintf(stderr, "comap-query: master refused: %s\n", answer.json.c_str());
    return 1;
  }
  if (out.empty()) {
    std::cout << nlohmann::json::parse(answer.json).dump(2) << "\n";
    return 0;
  }
  pcl_bridge::write_cloud(out, answer.points);
  std::cout << nlohmann::json{{"out", out}, {"points", answer.points.size()}}.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"comap-query: ask the master about the fused global map"};
  app.require_subcommand(1);
  dds::DomainOptions domain;
  double timeout = 30;
  dds::add_domain_options(app, domain);
  app.add_option("--timeout", timeout, "seconds to wait for the master")
      ->check(CLI::PositiveNumber);
  std::string out;
  std::vector<double> lo, hi;
  auto* stats =
      app.add_subcommand("stats", "scans, robots, points, voxels, bounds, rejections (JSON)");
  auto* bbox = app.add_subcommand("bbox", "the map points inside a box, written to a file");
  bbox->add_option("--min", lo, "X Y Z")->expected(3)->required();
  bbox->add_option("--max", hi, "X Y Z")->expected(3)->required();
  bbox->add_option("--out", out, "output .ply or .pcd")->required();
  auto* exp = app.add_subcommand("export", "the whole fused map, written to a file");
  bool want_mesh = false;
  exp->add_option("--out", out, "output .ply or .pcd (points), .ply or .obj (--mesh)")->required();
  exp->add_flag("--mesh", want_mesh, "the fused textured mesh of all scans instead of the points");
  auto* landmarks = app.add_subcommand("landmarks", "the master's landmark map (JSON)");
  std::string landmark_class;
  std::vector<double> near;
  double radius = 0;
  landmarks->add_option("--class", landmark_class, "only this class (door, fire_extinguisher)");
  landmarks->add_option("--near", near, "X Y Z: only landmarks within --radius of this point")
      ->expected(3);
  landmarks->add_option("--radius", radius, "metres, with --near")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  auto check_extension = [](const std::string& path) {
    const auto dot = path.find_last_of('.');
    const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
    if (ext != "ply" && ext != "pcd" && ext != "PLY" && ext != "PCD")
      throw std::invalid_argument("--out '" + path + "': extension must be .ply or .pcd");
  };
  try {
    comap_msg_MapRequest request{};
    if (stats->parsed()) {
      request.query = comap_msg_QUERY_STATS;
    } else if (bbox->parsed()) {
      check_extension(out);
      request.query = comap_msg_QUERY_BBOX;
      for (int i = 0; i < 3; ++i) {
        request.min_corner[i] = lo[i];
        request.max_corner[i] = hi[i];
      }
    } else if (exp->parsed() && want_mesh) {
      const auto dot = out.find_last_of('.');
      const std::string ext = dot == std::string::npos ? "" : out.substr(dot + 1);
      if (ext != "ply" && ext != "obj" && ext != "PLY" && ext != "OBJ")
        throw std::invalid_argument("--out '" + out + "': a mesh is written as .ply or .obj");
      request.query = comap_msg_QUERY_EXPORT;
      std::snprintf(request.filter, sizeof request.filter, "{\"mesh\": true}");
      Answer answer = ask(domain, request, timeout);
      return finish_mesh(answer, out);
    } else if (exp->parsed()) {
      check_extension(out);
      request.query = comap_msg_QUERY_EXPORT;
    } else if (landmarks->parsed()) {
      request.query = comap_msg_QUERY_LANDMARKS;
      if (!near.empty() && radius <= 0) throw std::invalid_argument("--near needs --radius");
      nlohmann::json filter = nlohmann::json::object();
      if (!landmark_class.empty()) filter["class"] = landmark_class;
      if (!near.empty()) {
        filter["near"] = near;
        filter["radius"] = radius;
      }
      const std::string text = filter.dump();
      if (text.size() >= sizeof request.filter) throw std::invalid_argument("filter too long");
      std::snprintf(request.filter, sizeof request.filter, "%s", text.c_str());
    }
    return finish(ask(domain, request, timeout), out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comap-query: %s\n", e.what());
    return 1;
  }
}
