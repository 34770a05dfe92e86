#include "offline_mapping.h"

#include <filesystem>
#include <stdexcept>

#include "dds/cdr.h"
#include "dds/scan_convert.h"
#include "dds/scan_log.h"
#include "map/voxel_map.h"
#include "scan_ingest.h"
#include "scan_store.h"

namespace comap::sim {

OfflineMappingResult map_logs(const std::vector<std::string>& logs, const std::string& store_path,
                              double voxel_size,
                              const std::optional<master::ScanMapperOptions>& mapping) {
  namespace fs = std::filesystem;
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(store_path + suffix);
  master::ScanStore store(store_path);
  map::VoxelMap map(voxel_size);
  // One connection serves both verbs: storing and fusing run in turn on this thread.
  master::ScanIngest ingest =
      mapping ? master::ScanIngest(store, store, {}, map, dds::scan_from_cdr, *mapping)
              : master::ScanIngest(store, store, {}, map, dds::scan_from_cdr);
  OfflineMappingResult out;
  for (const std::string& log : logs) {
    dds::ScanLogReader reader(log);
    while (auto sample = reader.next()) {
      std::vector<master::IncomingScan> batch(1);
      batch[0].record = dds::from_wire(*sample);
      batch[0].payload = dds::encode_cdr(sample.get(), &comap_msg_Scan_desc);
      ++out.scans;
      for (const auto& outcome : ingest.ingest(std::move(batch)))
        if (outcome.status == scan::AckStatus::rejected)
          throw std::runtime_error(log + ": scan " + outcome.robot_id + "#" +
                                   std::to_string(outcome.seq) + " rejected: " + outcome.reason +
                                   " " + outcome.detail);
        else if (outcome.status == scan::AckStatus::stored)
          ++out.stored;
    }
  }
  const master::MappingCounters& c = ingest.mapping_counters();
  out.registrations_tried = c.registrations_tried;
  out.registrations_applied = c.registrations_applied;
  out.scans_moved = c.scans_moved;
  out.refused = c.refused;
  out.map_points = map.points();
  if (const master::ScanMapper* mapper = ingest.mapper())
    for (const auto& l : mapper->links())
      out.links.push_back({mapper->graph().robot_id(l.a), mapper->graph().robot_id(l.b),
                           mapper->graph().seq(l.a), mapper->graph().seq(l.b), l.T_a_b, l.active});
  return out;
}

}  // namespace comap::sim
