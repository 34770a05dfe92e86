#include "dds/cdr.h"

#include <gtest/gtest.h>

#include <cstring>

#include "common/dds/test_scans.h"
#include "dds/scan_convert.h"
#include "stereo.h"

namespace comap::dds {
namespace cdr_test {

TEST(Cdr, ScanRoundTripsThroughCycloneSerializer) {
  const scan::ScanRecord original = testing_support::make_test_scan(42);
  const WireScan wire(original);
  const auto bytes = encode_cdr(&wire.msg(), &comap_msg_Scan_desc);
  ASSERT_GE(bytes.size(), 4u + original.image.size() * 3);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);  // CDR little-endian

  auto decoded = decode_cdr_as<comap_msg_Scan>(bytes, &comap_msg_Scan_desc);
  const scan::ScanRecord back = from_wire(*decoded);
  EXPECT_EQ(back.robot_id, "rosi-1");
  EXPECT_EQ(back.seq, 42u);
  EXPECT_EQ(back.stamp, original.stamp);
  EXPECT_EQ(back.image.rows, original.image.rows);
  EXPECT_EQ(back.image.cols, original.image.cols);
  ASSERT_EQ(back.image.ranges.size(), original.image.ranges.size());
  for (std::size_t i = 0; i < back.image.ranges.size(); ++i)
    ASSERT_NEAR(back.image.ranges[i], original.image.ranges[i], 1e-6) << i;
  EXPECT_EQ(back.image.intensities, original.image.intensities);
  EXPECT_EQ(back.image.beam_angles, original.image.beam_angles);
  EXPECT_TRUE(back.T_world_robot.isApprox(original.T_world_robot, 1e-12));
  EXPECT_TRUE(back.T_robot_sensor.isApprox(original.T_robot_sensor, 1e-12));
  ASSERT_EQ(back.features.size(), 1u);
  EXPECT_EQ(back.features[0].feature_class, "door");
  EXPECT_DOUBLE_EQ(back.features[0].size[1], 2.0);
}

TEST(Cdr, TruncatedOrForeignBytesAreRejectedWithAReason) {
  const WireScan wire(testing_support::make_test_scan(1));
  auto bytes = encode_cdr(&wire.msg(), &comap_msg_Scan_desc);
  for (std::size_t keep :
       {std::size_t{0}, std::size_t{3}, std::size_t{20}, bytes.size() / 2, bytes.size() - 1}) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + keep);
    EXPECT_THROW(decode_cdr(cut.data(), cut.size(), &comap_msg_Scan_desc), CdrError) << keep;
  }
  bytes[1] = 0x07;  // not plain CDR
  try {
    decode_cdr(bytes.data(), bytes.size(), &comap_msg_Scan_desc);
    FAIL() << "accepted a foreign encapsulation";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("encapsulation"), std::string::npos);
  }
}

// Four bytes (a header and nothing else) handed the normalizer the null data() of an empty
// vector, which its declaration forbids (undefined behaviour, found by fuzz_scan_cdr).
TEST(Cdr, AHeaderWithNoBodyIsRejectedNamingIt) {
  for (const auto* desc : {&comap_msg_Scan_desc, &comap_msg_StereoFrame_desc}) {
    const std::uint8_t header[4] = {0x00, 0x01, 0x00, 0x00};
    try {
      decode_cdr(header, sizeof header, desc);
      ADD_FAILURE() << "accepted a header without a body as " << desc->m_typename;
    } catch (const CdrError& e) {
      EXPECT_NE(std::string(e.what()).find("only the header"), std::string::npos) << e.what();
    }
  }
}

TEST(Cdr, SequenceLongerThanItsIdlBoundIsRejected) {
  // A scan claiming more ranges than MAX_SCAN_POINTS must not be deserialized.
  scan::ScanRecord big = testing_support::make_test_scan(1, 1, 1);
  big.image.ranges.assign(comap_msg_MAX_SCAN_POINTS + 1, 1.0f);
  const WireScan wire(big);
  EXPECT_THROW(encode_cdr(&wire.msg(), &comap_msg_Scan_desc), CdrError);
  // The same violation arriving as bytes: patch the length of a valid image's ranges.
  scan::ScanRecord small = testing_support::make_test_scan(1, 1, 2);
  const WireScan ok(small);
  auto bytes = encode_cdr(&ok.msg(), &comap_msg_Scan_desc);
  // ranges_mm length field: find the uint32 2 followed by the two uint16 ranges.
  bool patched = false;
  for (std::size_t i = 4; i + 8 <= bytes.size(); i += 4) {
    std::uint32_t v;
    std::memcpy(&v, &bytes[i], 4);
    std::uint16_t r0;
    std::memcpy(&r0, &bytes[i + 4], 2);
    if (v == 2 && r0 == ok.msg().image.ranges_mm._buffer[0]) {
      v = comap_msg_MAX_SCAN_POINTS + 1;
      std::memcpy(&bytes[i], &v, 4);
      patched = true;
      break;
    }
  }
  ASSERT_TRUE(patched);
  EXPECT_THROW(decode_cdr(bytes.data(), bytes.size(), &comap_msg_Scan_desc), CdrError);
}

TEST(ScanConvert, RangesBecomeMillimetresAndInvalidOnesNoReturn) {
  EXPECT_EQ(range_to_mm(1.2344f), 1234);
  EXPECT_EQ(range_to_mm(0.0f), 0);
  EXPECT_EQ(range_to_mm(-1.0f), 0);
  EXPECT_EQ(range_to_mm(std::nanf("")), 0);
  EXPECT_EQ(range_to_mm(70.0f), 0);
}

TEST(ScanConvert, NonUnitQuaternionStaysNonRigid) {
  comap_msg_Pose pose{};
  pose.rotation_xyzw[3] = 1.5;  // |q| != 1
  EXPECT_FALSE(geometry::is_rigid(from_wire(pose)));
  pose.rotation_xyzw[3] = 1.0;
  EXPECT_TRUE(geometry::is_rigid(from_wire(pose)));
}

}  // namespace cdr_test
}  // namespace comap::dds
