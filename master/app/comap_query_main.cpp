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

namespace {

using namespace comap;
using Steady = std::chrono::steady_clock;

struct Answer {
  bool ok = false;
  std::string json;
  std::vector<Eigen::Vector3f> points;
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
  std::map<std::uint32_t, std::vector<float>> chunks;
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
      chunks[reply.chunk_index].assign(reply.points_xyz._buffer,
                                       reply.points_xyz._buffer + reply.points_xyz._length);
    });
  }
  for (const auto& [index, xyz] : chunks)
    for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
      answer.points.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  return answer;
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
  exp->add_option("--out", out, "output .ply or .pcd")->required();
  auto* landmarks = app.add_subcommand("landmarks", "the master's landmark map (JSON)");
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
    } else if (exp->parsed()) {
      check_extension(out);
      request.query = comap_msg_QUERY_EXPORT;
    } else if (landmarks->parsed()) {
      request.query = comap_msg_QUERY_LANDMARKS;
    }
    return finish(ask(domain, request, timeout), out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comap-query: %s\n", e.what());
    return 1;
  }
}
