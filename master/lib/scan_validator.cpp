#include "scan_validator.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "geometry/pose.h"
#include "scan/robot_id.h"
#include "text/printable.h"

namespace comap::master {
namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buffer[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

ScanRejection reject(RejectReason reason, std::string detail) {
  return {reason, std::move(detail)};
}

// The first non-finite entry of a matrix, as "name(r,c) = value".
template <typename Matrix>
std::optional<std::string> first_non_finite(const Matrix& m, const char* name) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      if (!std::isfinite(m(r, c)))
        return format("%s(%ld,%ld) = %g", name, static_cast<long>(r), static_cast<long>(c),
                      static_cast<double>(m(r, c)));
  return std::nullopt;
}

// The first non-finite float of a vector, as "name[i] = value".
std::optional<std::string> first_non_finite(const std::vector<float>& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return format("%s[%zu] = %g", name, i, static_cast<double>(v[i]));
  return std::nullopt;
}

}  // namespace

const std::vector<RejectReason>& reject_reasons() {
  static const std::vector<RejectReason> all = {
      RejectReason::unknown_robot,  RejectReason::oversized,
      RejectReason::bad_size,       RejectReason::non_finite,
      RejectReason::non_rigid_pose, RejectReason::pose_out_of_bounds,
      RejectReason::bad_covariance, RejectReason::range_out_of_bounds,
      RejectReason::empty_scan,     RejectReason::bad_mesh_recipe,
      RejectReason::bad_text,       RejectReason::bad_stamp,
  };
  return all;
}

std::string_view reject_reason_name(RejectReason reason) {
  switch (reason) {
    case RejectReason::unknown_robot:
      return "unknown_robot";
    case RejectReason::oversized:
      return "oversized";
    case RejectReason::bad_size:
      return "bad_size";
    case RejectReason::non_finite:
      return "non_finite";
    case RejectReason::non_rigid_pose:
      return "non_rigid_pose";
    case RejectReason::pose_out_of_bounds:
      return "pose_out_of_bounds";
    case RejectReason::bad_covariance:
      return "bad_covariance";
    case RejectReason::range_out_of_bounds:
      return "range_out_of_bounds";
    case RejectReason::empty_scan:
      return "empty_scan";
    case RejectReason::bad_mesh_recipe:
      return "bad_mesh_recipe";
    case RejectReason::bad_text:
      return "bad_text";
    case RejectReason::bad_stamp:
      return "bad_stamp";
  }
  return "unknown";
}

const std::vector<std::string_view>& reject_reason_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> out;
    for (RejectReason r : reject_reasons()) out.push_back(reject_reason_name(r));
    return out;
  }();
  return names;
}

namespace {

using R = RejectReason;
using Verdict = std::optional<ScanRejection>;

// Identity: a well-formed id (shown escaped: it may hold anything), then one of the fleet.
Verdict check_identity(const scan::ScanRecord& scan, const ValidationLimits& limits) {
  if (!scan::is_well_formed_robot_id(scan.robot_id, limits.max_robot_id_length))
    return reject(R::unknown_robot, "robot_id '" +
                                        text::escape_for_display(scan.robot_id.substr(0, 80)) +
                                        "' is not a well-formed robot id");
  if (!limits.allowed_robots.empty() && !limits.allowed_robots.count(scan.robot_id))
    return reject(R::unknown_robot, "robot_id '" + scan.robot_id + "' is not an allowed robot");
  return std::nullopt;
}

// Sizes: first against the limits (so no huge allocation is ever trusted), then for
// agreement with rows x cols.
Verdict check_sizes(const scan::ScanRecord& scan, const ValidationLimits& limits) {
  const range::RangeImage& image = scan.image;
  if (image.rows > limits.max_rows)
    return reject(R::oversized, format("rows = %d > %d", image.rows, limits.max_rows));
  if (image.cols > limits.max_cols)
    return reject(R::oversized, format("cols = %d > %d", image.cols, limits.max_cols));
  if (image.ranges.size() > limits.max_points)
    return reject(R::oversized,
                  format("ranges.size() = %zu > %zu", image.ranges.size(), limits.max_points));
  if (scan.features.size() > limits.max_features)
    return reject(R::oversized,
                  format("features.size() = %zu > %zu", scan.features.size(), limits.max_features));
  if (image.rows <= 0 || image.cols <= 0)
    return reject(R::bad_size, format("rows x cols = %d x %d", image.rows, image.cols));
  const std::size_t n = static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.cols);
  if (n > limits.max_points)
    return reject(R::oversized, format("rows x cols = %d x %d = %zu > %zu", image.rows, image.cols,
                                       n, limits.max_points));
  if (image.ranges.size() != n)
    return reject(R::bad_size, format("ranges.size() = %zu, rows x cols = %d x %d = %zu",
                                      image.ranges.size(), image.rows, image.cols, n));
  if (image.beam_angles.size() != static_cast<std::size_t>(image.cols))
    return reject(R::bad_size, format("beam_angles.size() = %zu, cols = %d",
                                      image.beam_angles.size(), image.cols));
  if (image.row_angles.size() != static_cast<std::size_t>(image.rows))
    return reject(R::bad_size, format("row_angles.size() = %zu, rows = %d", image.row_angles.size(),
                                      image.rows));
  if (!image.intensities.empty() && image.intensities.size() != n)
    return reject(R::bad_size, format("intensities.size() = %zu, rows x cols = %zu",
                                      image.intensities.size(), n));
  const bool has_colours = !image.colours_rgb.empty() || !image.colour_seen.empty();
  if (has_colours && (image.colours_rgb.size() != 3 * n || image.colour_seen.size() != n))
    return reject(R::bad_size, format("colours_rgb.size() = %zu, colour_seen.size() = %zu, "
                                      "rows x cols = %zu",
                                      image.colours_rgb.size(), image.colour_seen.size(), n));
  return std::nullopt;
}

// Every pose and covariance entry is finite.
Verdict check_pose_values(const scan::ScanRecord& scan, const ValidationLimits&) {
  if (auto bad = first_non_finite(scan.T_world_robot.matrix(), "T_world_robot"))
    return reject(R::non_finite, *bad);
  if (auto bad = first_non_finite(scan.T_robot_sensor.matrix(), "T_robot_sensor"))
    return reject(R::non_finite, *bad);
  if (auto bad = first_non_finite(scan.pose_covariance, "pose_covariance"))
    return reject(R::non_finite, *bad);
  return std::nullopt;
}

// How far a pose's rotation is from one, as "name: |R^T R - I| = ..., det R = ...".
std::string rigidity_detail(const char* name, const Eigen::Isometry3d& T) {
  return format(
      "%s: |R^T R - I| = %g, det R = %g", name,
      (T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
      T.linear().determinant());
}

// Both poses are a rotation and a translation, within the distance limits.
Verdict check_pose(const scan::ScanRecord& scan, const ValidationLimits& limits) {
  if (!geometry::is_rigid(scan.T_world_robot, limits.rigid_tolerance))
    return reject(R::non_rigid_pose, rigidity_detail("T_world_robot", scan.T_world_robot));
  if (!geometry::is_rigid(scan.T_robot_sensor, limits.rigid_tolerance))
    return reject(R::non_rigid_pose, rigidity_detail("T_robot_sensor", scan.T_robot_sensor));
  if (const double t = scan.T_world_robot.translation().norm(); t > limits.max_translation)
    return reject(R::pose_out_of_bounds,
                  format("|T_world_robot.translation| = %g m > %g m", t, limits.max_translation));
  if (const double t = scan.T_robot_sensor.translation().norm(); t > limits.max_sensor_offset)
    return reject(R::pose_out_of_bounds, format("|T_robot_sensor.translation| = %g m > %g m", t,
                                                limits.max_sensor_offset));
  return std::nullopt;
}

// The pose covariance is symmetric (relative to its largest entry) with no negative variance.
Verdict check_covariance(const scan::ScanRecord& scan, const ValidationLimits& limits) {
  const geometry::Matrix6d& C = scan.pose_covariance;
  const double scale = std::max(1.0, C.cwiseAbs().maxCoeff());
  for (int r = 0; r < 6; ++r) {
    if (C(r, r) < 0.0)
      return reject(R::bad_covariance, format("pose_covariance(%d,%d) = %g < 0", r, r, C(r, r)));
    for (int c = r + 1; c < 6; ++c)
      if (std::abs(C(r, c) - C(c, r)) > limits.covariance_symmetry_tolerance * scale)
        return reject(R::bad_covariance, format("pose_covariance(%d,%d) = %g != (%d,%d) = %g", r, c,
                                                C(r, c), c, r, C(c, r)));
  }
  return std::nullopt;
}

// Every number of every feature is finite.
Verdict check_feature_values(const scan::ScanRecord& scan, const ValidationLimits&) {
  for (std::size_t i = 0; i < scan.features.size(); ++i) {
    const scan::Feature& f = scan.features[i];
    bool finite = f.centre.allFinite() && f.normal.allFinite() && f.size.allFinite() &&
                  std::isfinite(f.confidence);
    for (const auto& corner : f.corners) finite = finite && corner.allFinite();
    if (!finite) return reject(R::non_finite, format("features[%zu] has a non-finite value", i));
  }
  return std::nullopt;
}

// The mesh recipe the master rebuilds the slave's mesh with: finite and within range.
Verdict check_mesh_recipe(const scan::ScanRecord& scan, const ValidationLimits&) {
  const auto& m = scan.mesh_recipe;
  if (!m) return std::nullopt;
  const bool finite = std::isfinite(m->edge_factor) && std::isfinite(m->range_noise) &&
                      std::isfinite(m->noise_factor);
  if (!finite) return reject(R::non_finite, "mesh recipe has a non-finite value");
  if (!(m->edge_factor >= 1.0f && m->edge_factor <= 50.0f) ||
      !(m->range_noise > 0.0f && m->range_noise <= 1.0f) ||
      !(m->noise_factor >= 0.0f && m->noise_factor <= 100.0f))
    return reject(R::bad_mesh_recipe,
                  format("mesh recipe edge_factor %g, range_noise %g, noise_factor %g",
                         m->edge_factor, m->range_noise, m->noise_factor));
  return std::nullopt;
}

// Angles, then ranges in one pass: each finite and within [0, max_range], at least one > 0.
// Runs after check_sizes, so ranges.size() == rows x cols.
Verdict check_ranges(const scan::ScanRecord& scan, const ValidationLimits& limits) {
  const range::RangeImage& image = scan.image;
  if (auto bad = first_non_finite(image.beam_angles, "beam_angles"))
    return reject(R::non_finite, *bad);
  if (auto bad = first_non_finite(image.row_angles, "row_angles"))
    return reject(R::non_finite, *bad);
  const std::size_t n = static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.cols);
  const float max_range = static_cast<float>(limits.max_range);
  const float* ranges = image.ranges.data();
  std::size_t valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float r = ranges[i];
    // One branch on the common path; NaN fails both comparisons.
    if (r >= 0.0f && r <= max_range) {
      valid += r > 0.0f;
      continue;
    }
    if (!std::isfinite(r))
      return reject(R::non_finite, format("range[%zu] = %g", i, static_cast<double>(r)));
    return reject(R::range_out_of_bounds, format("range[%zu] = %g m outside [0, %g]", i,
                                                 static_cast<double>(r), limits.max_range));
  }
  if (valid == 0) return reject(R::empty_scan, format("no valid return in %zu ranges", n));
  return std::nullopt;
}

// Text, last: every scan rejected before this check existed keeps its reason. Feature
// classes become map keys, counters and JSON strings (which must be UTF-8).
Verdict check_text(const scan::ScanRecord& scan, const ValidationLimits&) {
  for (std::size_t i = 0; i < scan.features.size(); ++i) {
    const std::string& name = scan.features[i].feature_class;
    if (!text::is_printable_utf8(name))
      return reject(R::bad_text, format("features[%zu].feature_class '", i) +
                                     text::escape_for_display(name.substr(0, 80)) +
                                     "' is not printable UTF-8");
  }
  return std::nullopt;
}

// The stamp, last (a check added after the others): not before the epoch, not further ahead
// of `now` than the limit.
Verdict check_stamp(const scan::ScanRecord& scan, const ValidationLimits& limits,
                    std::optional<Stamp> now) {
  const std::int64_t stamp = to_nanoseconds(scan.stamp);
  if (stamp < 0)
    return reject(R::bad_stamp, format("stamp = %lld ns is before the Unix epoch",
                                       static_cast<long long>(stamp)));
  if (now && scan.stamp > *now && scan.stamp - *now > limits.max_stamp_ahead)
    return reject(R::bad_stamp,
                  format("stamp is %.3f s ahead of the master's clock (limit %.3f s)",
                         std::chrono::duration<double>(scan.stamp - *now).count(),
                         std::chrono::duration<double>(limits.max_stamp_ahead).count()));
  return std::nullopt;
}

}  // namespace

std::optional<ScanRejection> validate_scan(const scan::ScanRecord& scan,
                                           const ValidationLimits& limits,
                                           std::optional<Stamp> now) {
  using Check = Verdict (*)(const scan::ScanRecord&, const ValidationLimits&);
  // The order is the contract: cheapest and most fundamental first, text last.
  static constexpr Check kChecks[] = {check_identity,    check_sizes,      check_pose_values,
                                      check_pose,        check_covariance, check_feature_values,
                                      check_mesh_recipe, check_ranges,     check_text};
  for (const Check check : kChecks)
    if (auto rejection = check(scan, limits)) return rejection;
  return check_stamp(scan, limits, now);
}

}  // namespace comap::master
