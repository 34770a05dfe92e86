// An incoming scan's bytes through the master's path. On the live domain Cyclone turns the
// received CDR into a comap_msg_Scan with dds_stream_normalize (every length checked against
// the buffer and the IDL bounds) and dds_stream_read; dds::decode_cdr calls exactly those two,
// so this is the receive path without a domain. Then what the ingest loop does with the
// sample (master/node/ingest_loop.cpp): dds::from_wire, the stored payload (encode_cdr), and
// validate_scan; for an accepted scan what the master computes from it (its points, the voxel
// map insert and remove, the slave's mesh from its recipe), and the store's read-back
// (scan_from_cdr of the payload) agreeing with the scan that was validated.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "dds/cdr.h"
#include "dds/scan_convert.h"
#include "map/scan_points.h"
#include "map/voxel_map.h"
#include "range/row_triangulation.h"
#include "range/textured_mesh.h"
#include "scan.h"
#include "scan_validator.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_scan_cdr: %s\n", what);
  std::abort();
}

// The master's default limits (any well-formed robot id).
const comap::master::ValidationLimits& limits() {
  static const comap::master::ValidationLimits l;
  return l;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace comap;
  dds::SamplePtr sample;
  try {
    sample = dds::decode_cdr(data, size, &comap_msg_Scan_desc);
  } catch (const dds::CdrError&) {
    return 0;  // named and refused: Cyclone drops such a sample before the master sees it
  }
  const auto& msg = *static_cast<const comap_msg_Scan*>(sample.get());
  const scan::ScanRecord record = dds::from_wire(msg);
  const std::vector<std::uint8_t> payload = dds::encode_cdr(&msg, &comap_msg_Scan_desc);
  const auto rejection = master::validate_scan(record, limits());
  if (rejection) {
    if (rejection->detail.empty()) fail("a rejection without a detail");
    return 0;
  }
  // Stored, then read back on a restart or for a mesh export.
  const scan::ScanRecord stored = dds::scan_from_cdr(payload);
  if (stored.image.ranges != record.image.ranges ||
      stored.features.size() != record.features.size())
    fail("the stored payload does not read back as the validated scan");
  if (master::validate_scan(stored, limits())) fail("the stored scan no longer validates");

  const map::ScanPoints points = map::scan_points(record.image);
  map::VoxelMap voxels(map::VoxelMap::voxel_size_for(0.005));
  voxels.insert(points, record.T_world_sensor());
  voxels.remove(points, record.T_world_sensor());
  if (!voxels.voxels().empty()) fail("removing the only scan left voxels behind");
  if (record.mesh_recipe) {
    range::RowTriangulator triangulator(*record.mesh_recipe);
    const mesh::Mesh mesh = range::textured_mesh(record.image, triangulator);
    if (!mesh.is_consistent()) fail("the scan's mesh is not consistent");
  }
  return 0;
}
