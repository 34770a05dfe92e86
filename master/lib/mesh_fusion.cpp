#include "mesh_fusion.h"

#include "range/textured_mesh.h"

namespace comap::master {

namespace {
bool same(const range::TriangulationOptions& a, const range::TriangulationOptions& b) {
  return a.edge_factor == b.edge_factor && a.range_noise == b.range_noise &&
         a.noise_factor == b.noise_factor && a.close_half_turn == b.close_half_turn;
}
}  // namespace

bool MeshFusion::add(const scan::ScanRecord& scan) {
  if (!scan.mesh_recipe) return false;
  if (!triangulator_ || !same(triangulator_->options(), *scan.mesh_recipe))
    triangulator_ = std::make_unique<range::RowTriangulator>(*scan.mesh_recipe);
  const mesh::Mesh part = range::textured_mesh(scan.image, *triangulator_);
  const Eigen::Isometry3f T = scan.T_world_sensor().cast<float>();
  const auto offset = static_cast<std::uint32_t>(mesh_.vertices.size());
  // Every fused vertex has a colour (mid grey where the scan had neither intensity nor
  // texture) and a normal (the triangulator always computes them).
  for (std::size_t i = 0; i < part.vertices.size(); ++i) {
    mesh_.vertices.push_back(T * part.vertices[i]);
    mesh_.normals.push_back(i < part.normals.size() ? Eigen::Vector3f(T.linear() * part.normals[i])
                                                    : Eigen::Vector3f::UnitZ());
    mesh_.colours.push_back(i < part.colours.size() ? part.colours[i]
                                                    : std::array<std::uint8_t, 3>{128, 128, 128});
  }
  for (const auto& t : part.triangles)
    mesh_.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  ++scans_;
  return true;
}

}  // namespace comap::master
