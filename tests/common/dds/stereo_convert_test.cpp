#include "dds/stereo_convert.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace comap::dds {
namespace stereo_convert_test {

camera::StereoFrame a_frame() {
  camera::StereoFrame f;
  f.camera.width = 8;
  f.camera.height = 6;
  f.camera.baseline = 0.2;
  f.left = cv::Mat(6, 8, CV_8UC3);
  f.right = cv::Mat(6, 8, CV_8UC3);
  cv::randu(f.left, 0, 255);
  cv::randu(f.right, 0, 255);
  f.T_world_left.translation() = Eigen::Vector3d(1, 2, 1.2);
  f.stamp_ns = 42;
  f.seq = 9;
  return f;
}

TEST(StereoConvert, AFrameCrossesTheWireUnchanged) {
  const camera::StereoFrame f = a_frame();
  const WireStereoFrame wire(f, "master");
  EXPECT_STREQ(wire.msg().robot_id, "master");
  const camera::StereoFrame g = from_wire(wire.msg());
  EXPECT_EQ(cv::norm(g.left, f.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(g.right, f.right, cv::NORM_INF), 0.0);
  EXPECT_EQ(g.camera.width, 8);
  EXPECT_EQ(g.camera.height, 6);
  EXPECT_EQ(g.camera.baseline, 0.2);
  EXPECT_EQ(g.camera.fx, f.camera.fx);
  EXPECT_TRUE(g.T_world_left.isApprox(f.T_world_left));
  EXPECT_EQ(g.stamp_ns, 42);
  EXPECT_EQ(g.seq, 9u);
}

// One case per reason a frame from the wire is refused.
TEST(StereoConvert, AFrameThatIsNoUsableStereoPairIsRefusedNamingWhy) {
  const camera::StereoFrame f = a_frame();
  const auto refused = [&](auto corrupt, const std::string& fragment) {
    const WireStereoFrame wire(f, "master");
    comap_msg_StereoFrame msg = wire.msg();
    corrupt(msg);
    try {
      from_wire(msg);
      ADD_FAILURE() << "accepted; expected: " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  refused([](comap_msg_StereoFrame& m) { m.left.encoding[0] = 'r'; }, "encoding");
  refused([](comap_msg_StereoFrame& m) { m.right.data._length -= 3; }, "bytes");
  refused([](comap_msg_StereoFrame& m) { m.right.width = 4; }, "differ in size");
  refused([](comap_msg_StereoFrame& m) { m.fx = 0; }, "camera model");
  refused([](comap_msg_StereoFrame& m) { m.baseline = std::nan(""); }, "camera model");
  refused([](comap_msg_StereoFrame& m) { m.T_world_left.rotation_xyzw[3] = 2; }, "rigid");
}

// 3 x 41887 x 34179 is 2^32 + 23: in 32-bit arithmetic the size check compared 23 bytes
// with 23 and copied 4.3 GB out of a 23-byte buffer.
TEST(StereoConvert, AnImageWhoseByteCountWrapsIn32BitsIsRefused) {
  const camera::StereoFrame f = a_frame();
  const WireStereoFrame wire(f, "master");
  comap_msg_StereoFrame msg = wire.msg();
  std::vector<std::uint8_t> bytes(23, 7);
  for (comap_msg_Image* im : {&msg.left, &msg.right}) {
    im->width = 41887;
    im->height = 34179;
    im->data._buffer = bytes.data();
    im->data._length = im->data._maximum = 23;
  }
  try {
    from_wire(msg);
    ADD_FAILURE() << "accepted a 41887 x 34179 image of 23 bytes";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("23 bytes, not 3 x 41887 x 34179"), std::string::npos)
        << e.what();
  }
}

}  // namespace stereo_convert_test
}  // namespace comap::dds
