#pragma once
// The master's ingest step (docs/architecture.md data flow): validate -> store durably -> fuse.
// A batch is stored, with the counts of its rejected scans, in one transaction before anything
// in it is acknowledged or fused, so an acknowledged scan is always on disk, a scan is fused at
// most once (the store's key) and a batch that failed to store is retried whole.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "map/voxel_map.h"
#include "scan/ack_status.h"
#include "scan/scan_record.h"
#include "scan_store.h"
#include "scan_validator.h"

namespace comap::master {

struct IncomingScan {
  scan::ScanRecord record;
  std::vector<std::uint8_t> payload;  // what gets stored (the scan's CDR bytes)
};

struct IngestOutcome {
  std::string robot_id;
  std::uint32_t seq = 0;
  scan::AckStatus status = scan::AckStatus::rejected;
  std::string reason;  // reject reason name, empty otherwise
  std::string detail;
};

class ScanIngest {
 public:
  ScanIngest(ScanStore& store, ValidationLimits limits, map::VoxelMap& map);

  // Re-fuses everything already in the store (a restarted master answers the same map).
  // decode turns a stored payload back into a scan; returns the number of scans fused.
  template <typename Decode>
  std::uint64_t reload(Decode&& decode) {
    std::uint64_t n = 0;
    store_.for_each([&](const StoredScan& stored) {
      fuse(decode(stored.payload));
      ++n;
    });
    return n;
  }

  // Throws StoreError when the batch could not be stored; then nothing of it was stored,
  // counted, acknowledged or fused and the caller may retry the same batch.
  std::vector<IngestOutcome> ingest(std::vector<IncomingScan> batch);

  std::uint64_t scans_fused() const { return scans_fused_; }
  const std::map<std::string, std::uint64_t>& scans_per_robot() const { return per_robot_; }
  // The slaves' geometric features (Alg. 1/2) that came with the fused scans, by class.
  const std::map<std::string, std::uint64_t>& features_per_class() const { return features_; }

 private:
  void fuse(const scan::ScanRecord& record);

  ScanStore& store_;
  ValidationLimits limits_;
  map::VoxelMap& map_;
  std::uint64_t scans_fused_ = 0;
  std::map<std::string, std::uint64_t> per_robot_;
  std::map<std::string, std::uint64_t> features_;
};

}  // namespace comap::master
