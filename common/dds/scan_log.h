#pragma once
// Scan logs: MCAP files whose `comap/scan` channel carries the Scan's CDR bytes with the IDL
// embedded as an omgidl schema (what `comap-sim record` writes and `comap-slave --replay`
// reads).
#include <string>

#include "dds/cdr_log.h"
#include "scan.h"
#include "scan/scan_record.h"

namespace comap::dds {

inline constexpr const char* kScanSchemaName = LogSchema<comap_msg_Scan>::name;

class ScanLogWriter {
 public:
  explicit ScanLogWriter(const std::string& path) : log_(path) {}
  void write(const scan::ScanRecord& record);
  void close() { log_.close(); }

 private:
  CdrLogWriter<comap_msg_Scan> log_;
};

using ScanSample = Sample<comap_msg_Scan>;
using ScanLogReader = CdrLogReader<comap_msg_Scan>;

// Reads the whole log once and returns how many scans it holds; throws like the reader.
std::size_t count_scans(const std::string& path);

}  // namespace comap::dds
