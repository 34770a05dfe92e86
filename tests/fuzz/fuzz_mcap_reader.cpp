// An MCAP file's bytes through log::McapReader as dds::CdrLogReader drives it: what
// comap-slave --replay and comap-sim info read (every record, the chunks, the summary), and
// each Scan on comap/scan decoded and converted (dds::decode_cdr, dds::from_wire). The reader
// takes a path, so each input is written to a file of this process first. A bad file must be
// a McapError naming the file and offset; anything else escaping is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dds/cdr_log.h"
#include "dds/scan_convert.h"
#include "scan.h"

namespace {

const std::string& input_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/comap-fuzz-mcap-" +
           std::to_string(getpid()) + ".mcap";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace comap;
  const std::string& path = input_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    dds::CdrLogReader<comap_msg_Scan> reader(path);
    while (auto sample = reader.next()) {
      const scan::ScanRecord record = dds::from_wire(*sample);
      if (record.image.ranges.size() != sample->image.ranges_mm._length) std::abort();
    }
  } catch (const log::McapError& e) {
    if (std::string(e.what()).find(path) == std::string::npos) {
      std::fprintf(stderr, "fuzz_mcap_reader: an error not naming the file: %s\n", e.what());
      std::abort();
    }
  }
  std::remove(path.c_str());
  return 0;
}
