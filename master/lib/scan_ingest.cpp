#include "scan_ingest.h"

#include <utility>

#include "map/scan_points.h"

namespace comap::master {

ScanIngest::ScanIngest(ScanStore& store, ValidationLimits limits, map::VoxelMap& map)
    : store_(store), limits_(std::move(limits)), map_(map) {}

void ScanIngest::fuse(const scan::ScanRecord& record) {
  map_.insert(map::scan_points(record.image), record.T_world_sensor());
  ++scans_fused_;
  ++per_robot_[record.robot_id];
  for (const auto& feature : record.features) ++features_[feature.feature_class];
}

std::vector<IngestOutcome> ScanIngest::ingest(std::vector<IncomingScan> batch) {
  std::vector<IngestOutcome> outcomes(batch.size());
  std::vector<StoredScan> to_store;
  std::vector<std::size_t> stored_index;  // batch position of each to_store entry
  to_store.reserve(batch.size());
  std::map<std::string, int> rejected;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto& record = batch[i].record;
    outcomes[i].robot_id = record.robot_id;
    outcomes[i].seq = record.seq;
    if (const auto rejection = validate_scan(record, limits_)) {
      outcomes[i].status = scan::AckStatus::rejected;
      outcomes[i].reason = std::string(reject_reason_name(rejection->reason));
      outcomes[i].detail = rejection->detail;
      ++rejected[outcomes[i].reason];
      continue;
    }
    to_store.push_back(StoredScan{record.robot_id, record.seq, to_nanoseconds(record.stamp),
                                  std::move(batch[i].payload)});
    stored_index.push_back(i);
  }
  // One transaction for the scans and the rejection counters: a failure leaves neither, so
  // the caller's retry of the batch stores and fuses it as if it came for the first time.
  const std::vector<scan::AckStatus> results = store_.put_batch(to_store, rejected);
  for (std::size_t k = 0; k < results.size(); ++k) {
    const std::size_t i = stored_index[k];
    if (results[k] == scan::AckStatus::duplicate) {
      outcomes[i].status = scan::AckStatus::duplicate;
      continue;
    }
    outcomes[i].status = scan::AckStatus::stored;
    fuse(batch[i].record);
  }
  return outcomes;
}

}  // namespace comap::master
