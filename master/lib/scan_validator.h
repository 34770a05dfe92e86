#pragma once
// Every scan that reaches the master passes here before it is stored, registered or fused.
// A bad scan yields a ScanRejection (a stable reason for counters, a detail for the log naming
// the first offending element), never an exception or a crash.
#include <chrono>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "scan/robot_id.h"
#include "scan/scan_record.h"
#include "time/stamp.h"

namespace comap::master {

enum class RejectReason {
  unknown_robot,        // empty, malformed or not an allowed robot id
  oversized,            // rows, cols, points or features beyond the limits
  bad_size,             // rows*cols disagrees with ranges / angles / intensities
  non_finite,           // NaN or Inf in a range, angle, pose, covariance or feature
  non_rigid_pose,       // T_world_robot or T_robot_sensor is not a rotation + translation
  pose_out_of_bounds,   // a pose translation beyond the limits
  bad_covariance,       // not symmetric, or a negative variance
  range_out_of_bounds,  // a range below 0 or above max_range
  empty_scan,           // no valid return at all
  bad_mesh_recipe,      // triangulation parameters that are non-finite or out of range
  bad_text,             // a text field (a feature class) not printable UTF-8
  bad_stamp,            // before the Unix epoch, or ahead of the master's clock
};

// The stable snake_case name ("bad_size", ...): counter keys and log fields.
std::string_view reject_reason_name(RejectReason reason);
// Every reason, in enum order.
const std::vector<RejectReason>& reject_reasons();
// Every reason's name, in enum order.
const std::vector<std::string_view>& reject_reason_names();

struct ScanRejection {
  RejectReason reason;
  std::string detail;  // e.g. "range[1234] = nan"
};

struct ValidationLimits {
  int max_rows = 1024;                            // the RoSi gives 120
  int max_cols = 2048;                            // the RoSi gives 400
  std::size_t max_points = std::size_t{1} << 20;  // rows*cols; the RoSi gives 48,000
  std::size_t max_features = 1024;
  double max_range = 80.0;  // metres: the LMS 200's own maximum (indoors ranges stay < 8 m)
  std::set<std::string> allowed_robots;                       // empty: any well-formed id
  std::size_t max_robot_id_length = scan::kMaxRobotIdLength;  // scan::is_well_formed_robot_id
  double max_translation = 10'000.0;            // metres, |T_world_robot.translation()|
  double max_sensor_offset = 10.0;              // metres, |T_robot_sensor.translation()|
  double rigid_tolerance = 1e-5;                // for geometry::is_rigid (poses cross the wire)
  double covariance_symmetry_tolerance = 1e-9;  // relative to the largest entry
  // How far a stamp may be ahead of the master's clock (robots' clocks differ a little).
  // Stamps are when a scan was measured and a replayed log is old, so there is no limit on
  // age; only a stamp before the Unix epoch is refused. A stamp far ahead would put the scan
  // after every later scan of its robot in the pose graph (stamp order).
  std::chrono::nanoseconds max_stamp_ahead = std::chrono::minutes(5);
};

// Nothing when the scan may be used, else the first problem found. Checks run cheapest and
// most fundamental first (identity, sizes, then values); values in one linear pass. Text is
// checked next, and shown escaped (text::escape_for_display) in every detail; the stamp
// last, against `now` (the master's clock when the scan arrived; without it only the epoch
// bound is checked).
std::optional<ScanRejection> validate_scan(const scan::ScanRecord& scan,
                                           const ValidationLimits& limits = {},
                                           std::optional<Stamp> now = std::nullopt);

}  // namespace comap::master
