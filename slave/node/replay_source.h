#pragma once
// Scans replayed from an MCAP scan log (comap-sim record writes them; dds/scan_log.h). The
// whole log is read once at construction, so a corrupt or truncated log fails, naming the
// file and the offset, before anything is published.
#include <string>

#include "scan_source.h"

namespace comap::slave {

class ReplaySource : public ScanSource {
 public:
  explicit ReplaySource(const std::string& path);
  std::optional<OutgoingScan> next() override;
  std::size_t total() const override { return total_; }

 private:
  std::size_t total_;
  dds::ScanLogReader reader_;
};

}  // namespace comap::slave
