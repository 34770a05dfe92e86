#include "stereo_source.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>

#include "dds/cdr_log.h"
#include "dds/endpoints.h"
#include "dds/stereo_convert.h"
#include "dds/waitset.h"

namespace comap::master {

namespace {

using Steady = std::chrono::steady_clock;

class LoggedStereo : public StereoSource {
 public:
  LoggedStereo(const std::string& path, double rate_hz) : reader_(path), rate_hz_(rate_hz) {}

  std::optional<camera::StereoFrame> next() override {
    std::unique_lock<std::mutex> lock(mutex_);
    if (rate_hz_ > 0) {
      wake_.wait_until(lock, due_, [&] { return stopped_; });
      due_ += std::chrono::duration_cast<Steady::duration>(
          std::chrono::duration<double>(1.0 / rate_hz_));
    }
    if (stopped_) return std::nullopt;
    const auto msg = reader_.next();
    if (!msg) return std::nullopt;
    ++frames_;
    return dds::from_wire(*msg);
  }
  void stop() override {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    wake_.notify_all();
  }
  nlohmann::json stats() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return {{"source", reader_.path()}, {"frames", frames_}};
  }

 private:
  dds::CdrLogReader<comap_msg_StereoFrame> reader_;
  double rate_hz_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Steady::time_point due_ = Steady::now();
  bool stopped_ = false;
  std::uint64_t frames_ = 0;
};

class TopicStereo : public StereoSource {
 public:
  TopicStereo(const dds::Participant& participant, std::string camera_id)
      : reader_(participant, dds::stereo_reader_qos()),
        waitset_(participant),
        camera_id_(std::move(camera_id)) {
    waitset_.attach_data(reader_.get());
  }

  std::optional<camera::StereoFrame> next() override {
    while (!stopped_) {
      std::optional<camera::StereoFrame> frame;
      reader_.take_each(
          [&](const comap_msg_StereoFrame& msg, const dds_sample_info_t&) { frame = accept(msg); },
          1);
      if (frame) return frame;
      waitset_.wait(0.5);
    }
    return std::nullopt;
  }
  void stop() override {
    stopped_ = true;
    waitset_.wake();
  }
  nlohmann::json stats() const override {
    return {{"source", "comap/stereo"},   {"camera", camera_id_},
            {"frames", frames_.load()},   {"dropped", dropped_.load()},
            {"refused", refused_.load()}, {"other_cameras", foreign_.load()}};
  }

 private:
  std::optional<camera::StereoFrame> accept(const comap_msg_StereoFrame& msg) {
    if (std::strncmp(msg.robot_id, camera_id_.c_str(), sizeof msg.robot_id) != 0) {
      ++foreign_;
      return std::nullopt;
    }
    try {
      camera::StereoFrame frame = dds::from_wire(msg);
      if (frames_ > 0 && frame.seq > last_seq_ + 1) dropped_ += frame.seq - last_seq_ - 1;
      last_seq_ = frame.seq;
      ++frames_;
      return frame;
    } catch (const std::invalid_argument&) {
      ++refused_;
      return std::nullopt;
    }
  }

  dds::Reader<comap_msg_StereoFrame> reader_;
  dds::WaitSet waitset_;
  std::string camera_id_;
  std::atomic<bool> stopped_{false};
  std::atomic<std::uint64_t> frames_{0}, dropped_{0}, refused_{0}, foreign_{0};
  std::uint32_t last_seq_ = 0;
};

}  // namespace

std::unique_ptr<StereoSource> logged_stereo(const std::string& path, double rate_hz) {
  return std::make_unique<LoggedStereo>(path, rate_hz);
}

std::unique_ptr<StereoSource> topic_stereo(const dds::Participant& participant,
                                           const std::string& camera_id) {
  return std::make_unique<TopicStereo>(participant, camera_id);
}

}  // namespace comap::master
