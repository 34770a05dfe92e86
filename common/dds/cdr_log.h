#pragma once
// MCAP logs of one IDL topic: a channel carrying the samples' CDR bytes ("cdr" message
// encoding) with the IDL embedded as an omgidl schema, so standard MCAP tools decode them.
#include <memory>
#include <string>

#include "dds/cdr.h"
#include "dds/omgidl_schemas.h"
#include "dds/topics.h"
#include "log/mcap_reader.h"
#include "log/mcap_writer.h"

namespace comap::dds {

// The omgidl schema of each logged type: its fully qualified name and the IDL text.
template <typename T>
struct LogSchema;
template <>
struct LogSchema<comap_msg_Scan> {
  static constexpr const char* name = "comap::msg::Scan";
  static const char* text() { return scan_omgidl_schema(); }
};
template <>
struct LogSchema<comap_msg_StereoFrame> {
  static constexpr const char* name = "comap::msg::StereoFrame";
  static const char* text() { return stereo_omgidl_schema(); }
};

template <typename T>
using Sample = std::unique_ptr<T, SampleDeleter>;

template <typename T>
class CdrLogWriter {
 public:
  explicit CdrLogWriter(const std::string& path) : writer_(path, log::McapWriterOptions{}) {
    const auto schema = writer_.add_schema(LogSchema<T>::name, "omgidl", LogSchema<T>::text());
    channel_ = writer_.add_channel(schema, TopicTraits<T>::name, "cdr");
  }
  void write(const T& sample, std::int64_t stamp_ns) {
    const auto bytes = encode_cdr(&sample, TopicTraits<T>::descriptor());
    const auto stamp = static_cast<std::uint64_t>(stamp_ns);
    writer_.write(channel_, sequence_++, stamp, stamp, bytes.data(), bytes.size());
  }
  void close() { writer_.close(); }

 private:
  log::McapWriter writer_;
  std::uint16_t channel_ = 0;
  std::uint32_t sequence_ = 0;
};

// Reads the samples of T's topic; throws log::McapError naming the file and offset on a
// corrupt or truncated log or on a message that is not valid CDR of T.
template <typename T>
class CdrLogReader {
 public:
  explicit CdrLogReader(const std::string& path) : reader_(path) {}
  // The next sample, or nullptr at the clean end of the log.
  Sample<T> next() {
    log::McapMessage message;
    while (reader_.next(message)) {
      const auto& channel = reader_.channels().at(message.channel_id);
      if (channel.topic != TopicTraits<T>::name) continue;
      if (channel.message_encoding != "cdr")
        throw log::McapError(reader_.path(), message.record_offset,
                             "channel " + channel.topic + " has encoding '" +
                                 channel.message_encoding + "', expected cdr");
      try {
        auto sample =
            decode_cdr(message.data.data(), message.data.size(), TopicTraits<T>::descriptor());
        return Sample<T>(static_cast<T*>(sample.release()), sample.get_deleter());
      } catch (const CdrError& e) {
        throw log::McapError(
            reader_.path(), message.record_offset,
            "message " + std::to_string(message.sequence) + " is not a " + LogSchema<T>::name,
            e.what());
      }
    }
    return nullptr;
  }
  const std::string& path() const { return reader_.path(); }

 private:
  log::McapReader reader_;
};

}  // namespace comap::dds
