#include "dds/stereo_convert.h"

#include <cmath>
#include <stdexcept>

#include "dds/bounded_string.h"
#include "dds/scan_convert.h"
#include "geometry/pose.h"

namespace comap::dds {

namespace {

void point_image(comap_msg_Image& out, const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || !bgr.isContinuous())
    throw std::invalid_argument("stereo frame: images must be continuous CV_8UC3 (bgr8)");
  out.width = static_cast<std::uint16_t>(bgr.cols);
  out.height = static_cast<std::uint16_t>(bgr.rows);
  copy_bounded(out.encoding, "bgr8");
  out.data._buffer = const_cast<std::uint8_t*>(bgr.ptr<std::uint8_t>());
  out.data._length = out.data._maximum = static_cast<std::uint32_t>(bgr.total() * 3);
  out.data._release = false;
}

cv::Mat image_from_wire(const comap_msg_Image& im, const char* which) {
  if (std::string(im.encoding) != "bgr8")
    throw std::invalid_argument(std::string("stereo frame: ") + which + " image encoding '" +
                                im.encoding + "', expected bgr8");
  // In 64 bits: 3 x 65535 x 65535 does not fit 32, and a product wrapped to a small length
  // would let the copy below read gigabytes past the received bytes.
  const std::uint64_t expected = std::uint64_t{3} * im.width * im.height;
  if (im.width == 0 || im.height == 0 || im.data._length != expected)
    throw std::invalid_argument(std::string("stereo frame: ") + which + " image holds " +
                                std::to_string(im.data._length) + " bytes, not 3 x " +
                                std::to_string(im.width) + " x " + std::to_string(im.height));
  return cv::Mat(im.height, im.width, CV_8UC3, im.data._buffer).clone();
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

WireStereoFrame::WireStereoFrame(const camera::StereoFrame& frame, const std::string& robot_id) {
  copy_bounded(msg_.robot_id, robot_id);
  msg_.seq = frame.seq;
  msg_.stamp = frame.stamp_ns;
  msg_.T_world_left = to_wire(frame.T_world_left);
  msg_.fx = frame.camera.fx;
  msg_.fy = frame.camera.fy;
  msg_.cx = frame.camera.cx;
  msg_.cy = frame.camera.cy;
  msg_.baseline = frame.camera.baseline;
  point_image(msg_.left, frame.left);
  point_image(msg_.right, frame.right);
  msg_.truth_json = const_cast<char*>("");
}

camera::StereoFrame from_wire(const comap_msg_StereoFrame& msg) {
  if (!positive(msg.fx) || !positive(msg.fy) || !positive(msg.baseline) || !std::isfinite(msg.cx) ||
      !std::isfinite(msg.cy))
    throw std::invalid_argument(
        "stereo frame: the camera model (fx, fy, cx, cy, baseline) is "
        "not finite and positive");
  if (msg.left.width != msg.right.width || msg.left.height != msg.right.height)
    throw std::invalid_argument("stereo frame: left and right images differ in size");
  camera::StereoFrame frame;
  frame.left = image_from_wire(msg.left, "left");
  frame.right = image_from_wire(msg.right, "right");
  frame.camera.fx = msg.fx;
  frame.camera.fy = msg.fy;
  frame.camera.cx = msg.cx;
  frame.camera.cy = msg.cy;
  frame.camera.baseline = msg.baseline;
  frame.camera.width = msg.left.width;
  frame.camera.height = msg.left.height;
  frame.T_world_left = from_wire(msg.T_world_left);
  if (!geometry::is_rigid(frame.T_world_left, 1e-5))
    throw std::invalid_argument("stereo frame: T_world_left is not a rigid transform");
  frame.stamp_ns = msg.stamp;
  frame.seq = msg.seq;
  return frame;
}

}  // namespace comap::dds
