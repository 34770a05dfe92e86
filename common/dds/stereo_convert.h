#pragma once
// IDL <-> core conversion for stereo frames (comap/stereo and stereo MCAP logs). A
// WireStereoFrame points its C sequences at the frame's own image bytes, so publishing a
// 1.8 MB pair copies nothing.
#include <string>

#include "camera/stereo_frame.h"
#include "stereo.h"

namespace comap::dds {

class WireStereoFrame {
 public:
  // `frame` must outlive this (its images are not copied); images must be continuous CV_8UC3.
  WireStereoFrame(const camera::StereoFrame& frame, const std::string& robot_id);
  WireStereoFrame(const WireStereoFrame&) = delete;
  WireStereoFrame& operator=(const WireStereoFrame&) = delete;
  const comap_msg_StereoFrame& msg() const { return msg_; }

 private:
  comap_msg_StereoFrame msg_{};
};

// A frame that arrived: throws std::invalid_argument naming what is wrong when an image is not
// bgr8 of its stated size, the two images differ in size, or the camera model is not usable
// (focal lengths and baseline must be finite and positive). The images are copied out.
camera::StereoFrame from_wire(const comap_msg_StereoFrame& msg);

}  // namespace comap::dds
