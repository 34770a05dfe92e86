#include "scan_validator.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "dds/scan_convert.h"

namespace comap::master {
namespace scan_validator_test {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A full RoSi scan (120 x 400) of a room: ranges 0.5..7.5 m with a few missing returns.
scan::ScanRecord valid_scan() {
  scan::ScanRecord scan;
  scan.robot_id = "slave_1";
  scan.seq = 17;
  scan.stamp = from_nanoseconds(1'700'000'000'000'000'000);
  scan.T_world_robot = geometry::planar_pose(3.0, -2.0, 0.0, 0.4);
  scan.T_robot_sensor.translation() = Eigen::Vector3d(0.1, 0.0, 0.5);
  scan.image = range::RosiModel{}.empty_image();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> r(0.5f, 7.5f);
  for (std::size_t i = 0; i < scan.image.ranges.size(); ++i)
    scan.image.ranges[i] = i % 97 == 0 ? 0.0f : r(rng);
  scan.image.intensities.assign(scan.image.ranges.size(), 128);
  scan::Feature door;
  door.feature_class = "door";
  door.centre = Eigen::Vector3d(4, 1, 1);
  // Feature::corners{} does not zero Eigen vectors: set them explicitly.
  for (auto& corner : door.corners) corner = door.centre;
  scan.features.push_back(door);
  return scan;
}

ValidationLimits limits_with_fleet() {
  ValidationLimits limits;
  limits.allowed_robots = {"slave_1", "slave_2"};
  return limits;
}

TEST(ScanValidator, AValidScanPasses) {
  const auto rejection = validate_scan(valid_scan(), limits_with_fleet());
  EXPECT_FALSE(rejection) << reject_reason_name(rejection->reason) << ": " << rejection->detail;
  // Without a fleet list any well-formed id is accepted.
  EXPECT_FALSE(validate_scan(valid_scan(), ValidationLimits{}));
  // No intensities at all is fine too.
  auto scan = valid_scan();
  scan.image.intensities.clear();
  EXPECT_FALSE(validate_scan(scan, limits_with_fleet()));
}

TEST(ScanValidator, ReasonNamesAreStableSnakeCaseAndComplete) {
  const std::vector<std::string_view> expected = {
      "unknown_robot",  "oversized",          "bad_size",       "non_finite",
      "non_rigid_pose", "pose_out_of_bounds", "bad_covariance", "range_out_of_bounds",
      "empty_scan",     "bad_mesh_recipe",    "bad_text",       "bad_stamp"};
  EXPECT_EQ(reject_reason_names(), expected);
  ASSERT_EQ(reject_reasons().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(reject_reason_name(reject_reasons()[i]), expected[i]);
}

struct Corruption {
  const char* name;
  std::function<void(scan::ScanRecord&, ValidationLimits&)> apply;
  RejectReason reason;
  const char* detail;  // a substring the detail must contain
};

void PrintTo(const Corruption& c, std::ostream* os) { *os << c.name; }

class ScanValidatorRejects : public testing::TestWithParam<Corruption> {};

TEST_P(ScanValidatorRejects, WithTheRightReasonAndDetail) {
  auto scan = valid_scan();
  auto limits = limits_with_fleet();
  GetParam().apply(scan, limits);
  const auto rejection = validate_scan(scan, limits);
  ASSERT_TRUE(rejection);
  EXPECT_EQ(reject_reason_name(rejection->reason), reject_reason_name(GetParam().reason))
      << rejection->detail;
  EXPECT_NE(rejection->detail.find(GetParam().detail), std::string::npos) << rejection->detail;
}

using S = scan::ScanRecord;
using L = ValidationLimits;
using RR = RejectReason;

// One minimal corruption (or more) per reason.
std::vector<Corruption> corruptions() {
  return {
      Corruption{"robot_not_in_fleet", [](S& s, L&) { s.robot_id = "slave_9"; }, RR::unknown_robot,
                 "slave_9"},
      Corruption{"empty_robot_id", [](S& s, L&) { s.robot_id.clear(); }, RR::unknown_robot,
                 "robot_id ''"},
      Corruption{"robot_id_with_space",
                 [](S& s, L& l) {
                   s.robot_id = "slave 1";
                   l = {};
                 },
                 RR::unknown_robot, "not a well-formed"},
      Corruption{"robot_id_with_newline",
                 [](S& s, L& l) {
                   s.robot_id = "slave_1\n[info] forged";
                   l = {};
                 },
                 RR::unknown_robot, "robot_id 'slave_1\\x0A[info] forged'"},
      Corruption{"mesh_edge_factor_zero",
                 [](S& s, L&) {
                   s.mesh_recipe = comap::range::TriangulationOptions{};
                   s.mesh_recipe->edge_factor = 0.0f;
                 },
                 RR::bad_mesh_recipe, "edge_factor 0"},
      Corruption{"mesh_noise_nan",
                 [](S& s, L&) {
                   s.mesh_recipe = comap::range::TriangulationOptions{};
                   s.mesh_recipe->range_noise = kNan;
                 },
                 RR::non_finite, "mesh recipe"},
      Corruption{"colours_short",
                 [](S& s, L&) {
                   s.image.colours_rgb.assign(s.image.size() * 3 - 3, 0);
                   s.image.colour_seen.assign(s.image.size(), 0);
                 },
                 RR::bad_size, "colours"},
      Corruption{"too_many_rows", [](S& s, L&) { s.image.rows = 5000; }, RR::oversized,
                 "rows = 5000"},
      Corruption{"too_many_points", [](S&, L& l) { l.max_points = 10000; }, RR::oversized,
                 "> 10000"},
      Corruption{"too_many_features", [](S& s, L&) { s.features.resize(2000); }, RR::oversized,
                 "features"},
      Corruption{"one_range_missing", [](S& s, L&) { s.image.ranges.pop_back(); }, RR::bad_size,
                 "ranges.size() = 47999"},
      Corruption{"beam_angle_extra", [](S& s, L&) { s.image.beam_angles.push_back(0); },
                 RR::bad_size, "beam_angles.size() = 401"},
      Corruption{"row_angle_missing", [](S& s, L&) { s.image.row_angles.pop_back(); }, RR::bad_size,
                 "row_angles.size() = 119"},
      Corruption{"intensities_short", [](S& s, L&) { s.image.intensities.pop_back(); },
                 RR::bad_size, "intensities.size() = 47999"},
      Corruption{"zero_rows", [](S& s, L&) { s.image.rows = 0; }, RR::bad_size,
                 "rows x cols = 0 x 400"},
      Corruption{"nan_range", [](S& s, L&) { s.image.ranges[1234] = kNan; }, RR::non_finite,
                 "range[1234] = nan"},
      Corruption{"inf_range", [](S& s, L&) { s.image.ranges[47999] = kInf; }, RR::non_finite,
                 "range[47999] = inf"},
      Corruption{"nan_beam_angle", [](S& s, L&) { s.image.beam_angles[3] = kNan; }, RR::non_finite,
                 "beam_angles[3] = nan"},
      Corruption{"inf_row_angle", [](S& s, L&) { s.image.row_angles[119] = -kInf; }, RR::non_finite,
                 "row_angles[119] = -inf"},
      Corruption{"nan_pose", [](S& s, L&) { s.T_world_robot.translation().y() = kNan; },
                 RR::non_finite, "T_world_robot(1,3) = nan"},
      Corruption{"nan_sensor_pose", [](S& s, L&) { s.T_robot_sensor.linear()(0, 0) = kNan; },
                 RR::non_finite, "T_robot_sensor(0,0) = nan"},
      Corruption{"inf_covariance",
                 [](S& s, L&) { s.pose_covariance(2, 3) = s.pose_covariance(3, 2) = kInf; },
                 RR::non_finite, "pose_covariance(2,3) = inf"},
      Corruption{"nan_feature", [](S& s, L&) { s.features[0].corners[2].x() = kNan; },
                 RR::non_finite, "features[0]"},
      Corruption{"scaled_rotation", [](S& s, L&) { s.T_world_robot.linear() *= 1.1; },
                 RR::non_rigid_pose, "T_world_robot"},
      Corruption{"reflection", [](S& s, L&) { s.T_robot_sensor.linear()(2, 2) = -1.0; },
                 RR::non_rigid_pose, "det R = -1"},
      Corruption{"robot_far_away", [](S& s, L&) { s.T_world_robot.translation().x() = 1e6; },
                 RR::pose_out_of_bounds, "T_world_robot"},
      Corruption{"sensor_far_from_robot", [](S& s, L&) { s.T_robot_sensor.translation().z() = 50; },
                 RR::pose_out_of_bounds, "T_robot_sensor"},
      Corruption{"asymmetric_covariance", [](S& s, L&) { s.pose_covariance(1, 4) = 1e-3; },
                 RR::bad_covariance, "pose_covariance(1,4)"},
      Corruption{"negative_variance", [](S& s, L&) { s.pose_covariance(5, 5) = -1e-6; },
                 RR::bad_covariance, "pose_covariance(5,5)"},
      Corruption{"negative_range", [](S& s, L&) { s.image.ranges[7] = -0.5f; },
                 RR::range_out_of_bounds, "range[7] = -0.5"},
      Corruption{"range_beyond_max", [](S& s, L&) { s.image.ranges[100] = 200.0f; },
                 RR::range_out_of_bounds, "range[100] = 200"},
      Corruption{"feature_class_not_utf8",
                 [](S& s, L&) { s.features[0].feature_class = "door\xFF"; }, RR::bad_text,
                 "features[0].feature_class 'door\\xFF' is not printable UTF-8"},
      Corruption{"feature_class_with_newline",
                 [](S& s, L&) { s.features[0].feature_class = "door\n[info] forged"; },
                 RR::bad_text, "features[0].feature_class 'door\\x0A[info] forged'"},
      Corruption{"stamp_before_epoch", [](S& s, L&) { s.stamp = from_nanoseconds(-1); },
                 RR::bad_stamp, "before the Unix epoch"},
      Corruption{"mesh_edge_factor_negative",
                 [](S& s, L&) {
                   s.mesh_recipe = comap::range::TriangulationOptions{};
                   s.mesh_recipe->edge_factor = -3.0f;
                 },
                 RR::bad_mesh_recipe, "edge_factor -3"},
      Corruption{"no_return",
                 [](S& s, L&) { std::fill(s.image.ranges.begin(), s.image.ranges.end(), 0.0f); },
                 RR::empty_scan, "48000"},
  };
}

INSTANTIATE_TEST_SUITE_P(EachReason, ScanValidatorRejects, testing::ValuesIn(corruptions()),
                         [](const testing::TestParamInfo<Corruption>& info) {
                           return std::string(info.param.name);
                         });

TEST(ScanValidator, EveryReasonIsCoveredByACorruption) {
  std::set<RejectReason> covered;
  for (const Corruption& c : corruptions()) covered.insert(c.reason);
  for (RejectReason r : reject_reasons())
    EXPECT_TRUE(covered.count(r)) << reject_reason_name(r) << " has no corruption test";
}

TEST(ScanValidator, NamesTheFirstOffendingRange) {
  auto scan = valid_scan();
  scan.image.ranges[500] = -1.0f;
  scan.image.ranges[900] = kNan;
  const auto rejection = validate_scan(scan, limits_with_fleet());
  ASSERT_TRUE(rejection);
  EXPECT_EQ(rejection->reason, RejectReason::range_out_of_bounds);
  EXPECT_NE(rejection->detail.find("range[500]"), std::string::npos);
}

TEST(ScanValidator, RejectsAStampAheadOfTheMastersClockOnly) {
  const auto scan = valid_scan();
  const Stamp now = scan.stamp;
  const auto limits = limits_with_fleet();
  // Old stamps (a replayed log) and a clock a little ahead pass.
  EXPECT_FALSE(validate_scan(scan, limits, now + std::chrono::hours(24 * 365)));
  EXPECT_FALSE(validate_scan(scan, limits, now - limits.max_stamp_ahead));
  // Further ahead than the limit is refused, with how far.
  const auto rejection =
      validate_scan(scan, limits, now - limits.max_stamp_ahead - std::chrono::seconds(1));
  ASSERT_TRUE(rejection);
  EXPECT_EQ(rejection->reason, RejectReason::bad_stamp);
  EXPECT_NE(rejection->detail.find("301.000 s ahead"), std::string::npos) << rejection->detail;
  // Without a clock only the epoch bound applies.
  EXPECT_FALSE(validate_scan(scan, limits));
}

// Every float of comap_msg_Scan (idl/scan.idl, idl/common.idl) set to NaN, +Inf and -Inf on
// the wire: the scan the master decodes from it is rejected as non_finite, none passes.
// (Ranges travel as uint16 millimetres and cannot be non-finite.)
TEST(ScanValidator, EveryFloatOfTheWireScanIsChecked) {
  auto base = valid_scan();
  base.mesh_recipe = comap::range::TriangulationOptions{};
  base.mesh_recipe->range_noise = 0.005f;
  ASSERT_FALSE(validate_scan(dds::from_wire(dds::WireScan(base).msg()), limits_with_fleet()));
  using M = comap_msg_Scan;
  struct Field {
    std::string name;
    std::function<void(M&, double)> set;
  };
  std::vector<Field> fields;
  for (int i = 0; i < 3; ++i) {
    fields.push_back({"T_world_robot.translation[" + std::to_string(i) + "]",
                      [i](M& m, double v) { m.T_world_robot.translation[i] = v; }});
    fields.push_back({"T_robot_sensor.translation[" + std::to_string(i) + "]",
                      [i](M& m, double v) { m.T_robot_sensor.translation[i] = v; }});
  }
  for (int i = 0; i < 4; ++i) {
    fields.push_back({"T_world_robot.rotation_xyzw[" + std::to_string(i) + "]",
                      [i](M& m, double v) { m.T_world_robot.rotation_xyzw[i] = v; }});
    fields.push_back({"T_robot_sensor.rotation_xyzw[" + std::to_string(i) + "]",
                      [i](M& m, double v) { m.T_robot_sensor.rotation_xyzw[i] = v; }});
  }
  for (int i = 0; i < 36; ++i)
    fields.push_back({"pose_covariance[" + std::to_string(i) + "]",
                      [i](M& m, double v) { m.pose_covariance[i] = v; }});
  fields.push_back({"image.beam_angles[7]", [](M& m, double v) {
                      m.image.beam_angles._buffer[7] = static_cast<float>(v);
                    }});
  fields.push_back({"image.row_angles[3]",
                    [](M& m, double v) { m.image.row_angles._buffer[3] = static_cast<float>(v); }});
  const auto feature = [](M& m) -> comap_msg_Feature& { return m.features._buffer[0]; };
  for (int i = 0; i < 3; ++i) {
    fields.push_back({"features[0].centre[" + std::to_string(i) + "]",
                      [=](M& m, double v) { feature(m).centre[i] = v; }});
    fields.push_back({"features[0].normal[" + std::to_string(i) + "]",
                      [=](M& m, double v) { feature(m).normal[i] = v; }});
  }
  for (int i = 0; i < 12; ++i)
    fields.push_back({"features[0].corners[" + std::to_string(i) + "]",
                      [=](M& m, double v) { feature(m).corners[i] = v; }});
  for (int i = 0; i < 2; ++i)
    fields.push_back({"features[0].size[" + std::to_string(i) + "]",
                      [=](M& m, double v) { feature(m).size[i] = v; }});
  fields.push_back({"features[0].confidence",
                    [=](M& m, double v) { feature(m).confidence = static_cast<float>(v); }});
  fields.push_back(
      {"mesh.edge_factor", [](M& m, double v) { m.mesh.edge_factor = static_cast<float>(v); }});
  fields.push_back(
      {"mesh.range_noise", [](M& m, double v) { m.mesh.range_noise = static_cast<float>(v); }});
  fields.push_back(
      {"mesh.noise_factor", [](M& m, double v) { m.mesh.noise_factor = static_cast<float>(v); }});
  const double kDoubleNan = std::numeric_limits<double>::quiet_NaN();
  const double kDoubleInf = std::numeric_limits<double>::infinity();
  for (const Field& field : fields) {
    for (const double bad : {kDoubleNan, kDoubleInf, -kDoubleInf}) {
      dds::WireScan wire(base);
      field.set(wire.msg(), bad);
      const auto rejection = validate_scan(dds::from_wire(wire.msg()), limits_with_fleet());
      ASSERT_TRUE(rejection) << field.name << " = " << bad << " passed";
      EXPECT_EQ(rejection->reason, RejectReason::non_finite)
          << field.name << " = " << bad << ": " << rejection->detail;
    }
  }
  // A scan without a mesh sends an all-zero recipe; a NaN beside a zero edge factor is not
  // taken for "no mesh".
  auto no_mesh = valid_scan();
  dds::WireScan wire(no_mesh);
  ASSERT_FALSE(validate_scan(dds::from_wire(wire.msg()), limits_with_fleet()));
  wire.msg().mesh.noise_factor = kNan;
  const auto rejection = validate_scan(dds::from_wire(wire.msg()), limits_with_fleet());
  ASSERT_TRUE(rejection);
  EXPECT_EQ(rejection->reason, RejectReason::non_finite) << rejection->detail;
}

}  // namespace scan_validator_test
}  // namespace comap::master
