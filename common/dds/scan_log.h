#pragma once
// Scan logs: MCAP files whose `comap/scan` channel carries the Scan's CDR bytes with the IDL
// embedded as an omgidl schema (what `comap-sim record` writes and `comap-slave --replay`
// reads).
#include <memory>
#include <optional>
#include <string>

#include "dds/cdr.h"
#include "log/mcap_reader.h"
#include "log/mcap_writer.h"
#include "scan.h"
#include "scan/scan_record.h"

namespace comap::dds {

inline constexpr const char* kScanSchemaName = "comap::msg::Scan";

class ScanLogWriter {
 public:
  explicit ScanLogWriter(const std::string& path);
  void write(const scan::ScanRecord& record);
  void close() { writer_.close(); }

 private:
  log::McapWriter writer_;
  std::uint16_t channel_ = 0;
  std::uint32_t sequence_ = 0;
};

using ScanSample = std::unique_ptr<comap_msg_Scan, SampleDeleter>;

class ScanLogReader {
 public:
  // Throws log::McapError naming the file and offset on a corrupt or truncated log.
  explicit ScanLogReader(const std::string& path);
  // The next scan, or nullptr at the clean end of the log. A message that is not valid Scan
  // CDR throws log::McapError naming the file and the record's offset.
  ScanSample next();
  const std::string& path() const { return reader_.path(); }

 private:
  log::McapReader reader_;
};

// Reads the whole log once and returns how many scans it holds; throws like the reader.
std::size_t count_scans(const std::string& path);

}  // namespace comap::dds
