#pragma once
// An indexed triangle mesh: shared vertices with a per-vertex normal and (optionally) colour,
// triangles as three vertex indices wound counter-clockwise seen from the side the normal
// points to.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace comap::mesh {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;              // empty or one per vertex, unit length
  std::vector<std::array<std::uint8_t, 3>> colours;  // empty or one per vertex (RGB)
  std::vector<std::array<std::uint32_t, 3>> triangles;

  // Normals and colours are absent or complete and every index names a vertex.
  bool is_consistent() const {
    const std::size_t n = vertices.size();
    if (!normals.empty() && normals.size() != n) return false;
    if (!colours.empty() && colours.size() != n) return false;
    for (const auto& t : triangles)
      if (t[0] >= n || t[1] >= n || t[2] >= n) return false;
    return true;
  }
};

}  // namespace comap::mesh
