#pragma once
// The fused mesh of the map: every stored scan's row-ordered, textured mesh (rebuilt with the
// slave's own triangulation parameters) moved into the world frame and appended. Overlaps
// are kept as they are; the voxel map is the fused point representation.
#include <memory>

#include "mesh/mesh.h"
#include "range/row_triangulation.h"
#include "scan/scan_record.h"

namespace comap::master {

class MeshFusion {
 public:
  // Adds the scan's mesh; a scan without a mesh recipe is skipped (returns false).
  bool add(const scan::ScanRecord& scan);
  const mesh::Mesh& mesh() const { return mesh_; }
  std::size_t scans() const { return scans_; }

 private:
  std::unique_ptr<range::RowTriangulator> triangulator_;
  mesh::Mesh mesh_;
  std::size_t scans_ = 0;
};

}  // namespace comap::master
