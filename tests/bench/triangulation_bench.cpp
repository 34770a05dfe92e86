// Row-ordered triangulation against PCL's OrganizedFastMesh on the same clouds, and the
// range image -> organized cloud conversion.
//
// Clouds: a simulated RoSi scan (120 x 400, RosiModel defaults) of a furnished room,
// ray-cast against planes with seeded 5 mm noise and 1 cm quantization; and the 3DTK sample
// scan000 (226 x 360) when the shared data is present (path from $COMAP_SHARED_DATA, the
// COMAP_SHARED_DATA compile definition, or ../shared/data beside the source tree).
//
// PCL settings, chosen to be as close to comap's as PCL allows: the same fixed diagonal
// (TRIANGLE_LEFT_CUT joins top-right to bottom-left like comap's row order) and PCL's
// recommended TRIANGLE_ADAPTIVE_CUT; setMaxEdgeLength(a, b) = a + b * r with a = comap's
// noise term (4 x 5 mm) and b = 3 x the larger angular step (PCL has one threshold for all
// edge directions, comap one per direction); viewpoint at the origin, shadowed faces
// dropped. PCL neither orients the triangles nor computes normals; comap does both (and
// handles the rotation axis and the half-turn seam).
//
// Counters: `triangles` per scan, `points` per scan.
#include <benchmark/benchmark.h>
#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/surface/organized_fast_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cloud/organized_cloud.h"
#include "import_3dtk.h"
#include "range/range_image.h"
#include "range/row_triangulation.h"
#include "support/ray_box.h"

namespace {

using comap::range::RangeImage;
using comap::range::RosiModel;
using Eigen::Vector3f;

// ---- The simulated room ----------------------------------------------------------------

using comap::testing_support::ray_box;

// A 7 x 5 x 2.6 m room seen from a sensor 1.1 m above the floor looking along +x, with a
// cabinet, a table top, a pillar and an open door (a deep recess) in the far wall.
RangeImage simulated_room() {
  const RosiModel model;
  RangeImage image = model.empty_image();
  struct Box {
    Vector3f lo, hi;
  };
  const Box room{{-1.5f, -2.0f, -1.1f}, {5.5f, 3.0f, 1.5f}};
  const Box door{{5.5f, 0.2f, -1.1f}, {7.5f, 1.1f, 0.9f}};  // recess behind the far wall
  const Box objects[] = {
      {{2.5f, -2.0f, -1.1f}, {3.1f, -1.2f, 0.9f}},   // cabinet against the right wall
      {{1.5f, 0.6f, -0.35f}, {2.7f, 1.6f, -0.31f}},  // table top
      {{3.8f, -0.6f, -1.1f}, {4.1f, -0.3f, 1.5f}},   // pillar
  };
  std::mt19937 rng(42);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(model.range_noise));
  const float step = static_cast<float>(model.range_resolution);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const Vector3f d = comap::range::beam_point(1.0f, image.beam_angles[c], image.row_angles[r]);
      float t = ray_box(d, room.lo, room.hi, true);
      // Through the door opening in the far wall the ray goes on to the recess.
      const Vector3f at_wall = d * t;
      if (at_wall.x() > room.hi.x() - 1e-3f && at_wall.y() > door.lo.y() &&
          at_wall.y() < door.hi.y() && at_wall.z() < door.hi.z())
        t = std::max(t, ray_box(d, door.lo, door.hi, true));
      for (const Box& box : objects) {
        const float hit = ray_box(d, box.lo, box.hi, false);
        if (hit > 0.0f && hit < t) t = hit;
      }
      float range = t + noise(rng);
      range = std::round(range / step) * step;
      image.ranges[static_cast<std::size_t>(r) * image.cols + c] =
          range > 0.0f && range <= model.max_range ? range : 0.0f;
    }
  return image;
}

// ---- The 3DTK scan ---------------------------------------------------------------------

std::string shared_data() {
  if (const char* env = std::getenv("COMAP_SHARED_DATA")) return env;
#ifdef COMAP_SHARED_DATA
  return COMAP_SHARED_DATA;
#else
  std::string file = __FILE__;  // <root>/tests/bench/triangulation_bench.cpp
  for (int i = 0; i < 3; ++i) file = file.substr(0, file.find_last_of('/'));
  return file + "/../shared/data";
#endif
}

struct Cloud {
  std::string name;
  RangeImage image;
  comap::range::TriangulationOptions options;
  float max_angle_step = 0.0f;  // rad, for PCL's single threshold
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz;
};

Cloud make_cloud(std::string name, RangeImage image) {
  Cloud cloud;
  cloud.name = std::move(name);
  cloud.image = std::move(image);
  float step = 0.0f;
  for (std::size_t i = 1; i < cloud.image.beam_angles.size(); ++i)
    step = std::max(step, std::fabs(cloud.image.beam_angles[i] - cloud.image.beam_angles[i - 1]));
  for (std::size_t i = 1; i < cloud.image.row_angles.size(); ++i)
    step = std::max(step, std::fabs(cloud.image.row_angles[i] - cloud.image.row_angles[i - 1]));
  cloud.max_angle_step = step;
  const auto xyzi = comap::pcl_bridge::to_organized_cloud(cloud.image);
  cloud.xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::copyPointCloud(xyzi, *cloud.xyz);
  return cloud;
}

const Cloud& room() {
  static const Cloud cloud = make_cloud("room", simulated_room());
  return cloud;
}

const Cloud* scan_3dtk() {
  static const std::optional<Cloud> cloud = []() -> std::optional<Cloud> {
    const std::string path = shared_data() + "/3dtk/scan000.3d";
    if (!std::ifstream(path)) return std::nullopt;
    return make_cloud("3dtk", comap::slave::load_3dtk_scan(path).image);
  }();
  return cloud ? &*cloud : nullptr;
}

const Cloud* cloud_for(int which) { return which == 0 ? &room() : scan_3dtk(); }

bool skip_if_absent(benchmark::State& state, const Cloud* cloud) {
  if (cloud) return false;
  state.SkipWithError("3DTK sample scan not found (set COMAP_SHARED_DATA)");
  for (auto _ : state) {
  }
  return true;
}

// ---- Benchmarks ------------------------------------------------------------------------

// comap, working memory and mesh reused from scan to scan (how the slave runs it).
void BM_ComapRowTriangulation(benchmark::State& state, int which) {
  const Cloud* cloud = cloud_for(which);
  if (skip_if_absent(state, cloud)) return;
  comap::range::RowTriangulator triangulator(cloud->options);
  comap::mesh::Mesh mesh;
  for (auto _ : state) {
    triangulator.triangulate(cloud->image, mesh);
    benchmark::DoNotOptimize(mesh.triangles.data());
    benchmark::ClobberMemory();
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["points"] = static_cast<double>(cloud->image.size());
}

// comap through the one-shot function: a fresh mesh and working memory per scan.
void BM_ComapRowTriangulationFresh(benchmark::State& state, int which) {
  const Cloud* cloud = cloud_for(which);
  if (skip_if_absent(state, cloud)) return;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const comap::mesh::Mesh mesh = comap::range::triangulate_rows(cloud->image, cloud->options);
    triangles = mesh.triangles.size();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["points"] = static_cast<double>(cloud->image.size());
}

void BM_PclOrganizedFastMesh(benchmark::State& state, int which,
                             pcl::OrganizedFastMesh<pcl::PointXYZ>::TriangulationType type) {
  const Cloud* cloud = cloud_for(which);
  if (skip_if_absent(state, cloud)) return;
  pcl::OrganizedFastMesh<pcl::PointXYZ> mesher;
  mesher.setInputCloud(cloud->xyz);
  mesher.setTriangulationType(type);
  mesher.setTrianglePixelSize(1);
  mesher.setViewpoint(Eigen::Vector3f::Zero());
  mesher.storeShadowedFaces(false);
  const auto& o = cloud->options;
  mesher.setMaxEdgeLength(o.noise_factor * o.range_noise, o.edge_factor * cloud->max_angle_step);
  std::vector<pcl::Vertices> polygons;
  for (auto _ : state) {
    polygons.clear();
    mesher.reconstruct(polygons);
    benchmark::DoNotOptimize(polygons.data());
  }
  state.counters["triangles"] = static_cast<double>(polygons.size());
  state.counters["points"] = static_cast<double>(cloud->image.size());
}

void BM_RangeImageToOrganizedCloud(benchmark::State& state, int which) {
  const Cloud* cloud = cloud_for(which);
  if (skip_if_absent(state, cloud)) return;
  for (auto _ : state) {
    auto organized = comap::pcl_bridge::to_organized_cloud(cloud->image);
    benchmark::DoNotOptimize(organized.points.data());
  }
  state.counters["points"] = static_cast<double>(cloud->image.size());
}

using Mesher = pcl::OrganizedFastMesh<pcl::PointXYZ>;

BENCHMARK_CAPTURE(BM_ComapRowTriangulation, room_120x400, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ComapRowTriangulationFresh, room_120x400, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PclOrganizedFastMesh, room_120x400_adaptive_cut, 0,
                  Mesher::TRIANGLE_ADAPTIVE_CUT)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PclOrganizedFastMesh, room_120x400_left_cut, 0, Mesher::TRIANGLE_LEFT_CUT)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RangeImageToOrganizedCloud, room_120x400, 0)->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_ComapRowTriangulation, 3dtk_226x360, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ComapRowTriangulationFresh, 3dtk_226x360, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PclOrganizedFastMesh, 3dtk_226x360_adaptive_cut, 1,
                  Mesher::TRIANGLE_ADAPTIVE_CUT)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PclOrganizedFastMesh, 3dtk_226x360_left_cut, 1, Mesher::TRIANGLE_LEFT_CUT)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RangeImageToOrganizedCloud, 3dtk_226x360, 1)->Unit(benchmark::kMillisecond);

}  // namespace
