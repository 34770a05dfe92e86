#pragma once
// IDL <-> core conversion for scans. A WireScan owns the buffers its C sequences point to,
// so writing a scan needs no Cyclone allocation.
#include <cstdint>
#include <vector>

#include "common.h"
#include "scan.h"
#include "scan/scan_record.h"

namespace comap::dds {

comap_msg_Pose to_wire(const Eigen::Isometry3d& T);
Eigen::Isometry3d from_wire(const comap_msg_Pose& pose);

// Ranges go on the wire as uint16 millimetres (docs/architecture.md, "Frames, units, time");
// anything not representable (missing, non-finite, negative, beyond 65.535 m) becomes 0 = no
// return.
std::uint16_t range_to_mm(float metres);

class WireScan {
 public:
  explicit WireScan(const scan::ScanRecord& record);
  WireScan(const WireScan&) = delete;
  WireScan& operator=(const WireScan&) = delete;
  const comap_msg_Scan& msg() const { return msg_; }
  comap_msg_Scan& msg() { return msg_; }

 private:
  comap_msg_Scan msg_{};
  std::vector<float> beam_angles_, row_angles_;
  std::vector<std::uint16_t> ranges_mm_;
  std::vector<std::uint8_t> intensities_, colours_rgb_, colour_seen_;
  std::vector<comap_msg_Feature> features_;
};

// Converts what arrived; sizes are copied as they are (validation is the master's job), but
// no sequence is ever read past its own length.
scan::ScanRecord from_wire(const comap_msg_Scan& msg);

// A scan from its CDR bytes (what the master stores); throws CdrError for bytes that are not
// a valid Scan.
scan::ScanRecord scan_from_cdr(const std::vector<std::uint8_t>& bytes);

}  // namespace comap::dds
