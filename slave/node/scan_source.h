#pragma once
// Where a slave's scans come from: its scanner driver, a log replay (replay_source.h), or
// the simulator (sim/harness). The slave node publishes whatever the source gives, in order.
#include <cstddef>
#include <memory>
#include <optional>

#include "dds/scan_convert.h"
#include "dds/scan_log.h"

namespace comap::slave {

// One scan ready to publish: a sample decoded from a log, or a record converted for the wire.
struct OutgoingScan {
  dds::ScanSample sample;
  std::unique_ptr<dds::WireScan> wire;
  comap_msg_Scan& msg() { return sample ? *sample : wire->msg(); }
};

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  // The next scan, or nullopt when the source has no more.
  virtual std::optional<OutgoingScan> next() = 0;
  // How many scans the source will give in all.
  virtual std::size_t total() const = 0;
};

}  // namespace comap::slave
