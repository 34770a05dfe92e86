#pragma once
// Where the master's stereo frames come from: its camera driver on comap/stereo, or an MCAP
// log of such frames (comap-sim record-stereo writes one). The landmark mapping does not know
// which; the simulator's camera is one more driver publishing on comap/stereo.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "camera/stereo_frame.h"
#include "dds/participant.h"

namespace comap::master {

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  // The next frame; nullopt when the stream has ended or after stop(). May block.
  virtual std::optional<camera::StereoFrame> next() = 0;
  // Wakes a blocked next() from another thread; later calls return nullopt.
  virtual void stop() = 0;
  // What the source saw beyond the frames it returned (refused, dropped), as JSON.
  virtual nlohmann::json stats() const = 0;
};

// Frames of an MCAP stereo log, at `rate_hz` (0: as fast as they are taken). Throws
// log::McapError naming the file and offset for a log that cannot be read.
std::unique_ptr<StereoSource> logged_stereo(const std::string& path, double rate_hz);

// Frames of `camera_id` on comap/stereo. Frames of another id are ignored and counted; a frame
// that is not a valid stereo pair is refused and counted; gaps in the camera's seq are counted
// as dropped (the reader keeps only the newest frames when mapping falls behind).
// `participant` must outlive the source.
std::unique_ptr<StereoSource> topic_stereo(const dds::Participant& participant,
                                           const std::string& camera_id);

}  // namespace comap::master
