#include "dds/scan_log.h"

#include "dds/scan_convert.h"

namespace comap::dds {

void ScanLogWriter::write(const scan::ScanRecord& record) {
  const WireScan wire(record);
  log_.write(wire.msg(), to_nanoseconds(record.stamp));
}

std::size_t count_scans(const std::string& path) {
  ScanLogReader reader(path);
  std::size_t n = 0;
  while (reader.next()) ++n;
  return n;
}

}  // namespace comap::dds
