// comap-query: asks the master about the fused map over DDS (MapRequest/MapReply), so it works
// from any host on the domain. Flags, one request, and the file it writes.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cloud/cloud_io.h"
#include "dds/bounded_string.h"
#include "dds/cli_checks.h"
#include "dds/cli_options.h"
#include "dds/map_client.h"
#include "mesh/mesh_io.h"
#include "text/printable.h"

namespace {

using namespace comap;

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void require_extension(const std::string& path, std::initializer_list<const char*> allowed) {
  for (const char* ext : allowed)
    if (extension(path) == ext) return;
  std::string list;
  for (const char* ext : allowed) list += std::string(list.empty() ? "." : " or .") + ext;
  throw std::invalid_argument("--out '" + path + "': extension must be " + list);
}

int write_points(const dds::MapAnswer& answer, const std::string& out) {
  pcl_bridge::write_cloud(out, answer.geometry.vertices);
  std::cout << nlohmann::json{{"out", out}, {"points", answer.geometry.vertices.size()}}.dump()
            << "\n";
  return 0;
}

int write_mesh(const dds::MapAnswer& answer, const std::string& out) {
  if (extension(out) == "obj")
    mesh::write_obj_file(out, answer.geometry);
  else
    mesh::write_ply_file(out, answer.geometry);
  auto info = nlohmann::json::parse(answer.json);
  info["out"] = out;
  std::cout << info.dump() << "\n";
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
      ->check(cli::finite_positive());
  bool settled = false;
  app.add_flag("--settled", settled,
               "first wait (within --timeout) until the master has fused every scan it has "
               "acknowledged (stats: node.mapping_backlog 0), so the answer holds them all");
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
  landmarks->add_option("--radius", radius, "metres, with --near")->check(cli::finite_positive());
  CLI11_PARSE(app, argc, argv);

  try {
    dds::MapClient client(domain);
    const auto started = std::chrono::steady_clock::now();
    const auto left = [&] {
      return std::max(
          0.001,
          timeout -
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    };
    const auto ask = [&](const comap_msg_MapRequest& r) { return client.ask(r, left()); };
    if (settled) client.settled_stats(left());
    comap_msg_MapRequest request{};
    if (bbox->parsed()) {
      require_extension(out, {"ply", "pcd"});
      request.query = comap_msg_QUERY_BBOX;
      for (int i = 0; i < 3; ++i) {
        request.min_corner[i] = lo[i];
        request.max_corner[i] = hi[i];
      }
      return write_points(ask(request), out);
    }
    if (exp->parsed()) {
      require_extension(out, want_mesh ? std::initializer_list<const char*>{"ply", "obj"}
                                       : std::initializer_list<const char*>{"ply", "pcd"});
      request.query = comap_msg_QUERY_EXPORT;
      if (!want_mesh) return write_points(ask(request), out);
      dds::copy_bounded(request.filter, "{\"mesh\": true}");
      return write_mesh(ask(request), out);
    }
    request.query = stats->parsed() ? comap_msg_QUERY_STATS : comap_msg_QUERY_LANDMARKS;
    if (landmarks->parsed()) {
      if (!near.empty() && radius <= 0) throw std::invalid_argument("--near needs --radius");
      nlohmann::json filter = nlohmann::json::object();
      if (!landmark_class.empty()) filter["class"] = landmark_class;
      if (!near.empty()) filter["near"] = near, filter["radius"] = radius;
      const std::string text = filter.dump();
      if (text.size() >= sizeof request.filter) throw std::invalid_argument("filter too long");
      dds::copy_bounded(request.filter, text);
    }
    std::cout << nlohmann::json::parse(ask(request).json).dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comap-query: %s\n", text::escape_for_display(e.what()).c_str());
    return 1;
  }
}
