#include "dds/scan_log.h"

#include "dds/omgidl_schemas.h"
#include "dds/scan_convert.h"
#include "dds/topics.h"

namespace comap::dds {

ScanLogWriter::ScanLogWriter(const std::string& path) : writer_(path, log::McapWriterOptions{}) {
  const auto schema = writer_.add_schema(kScanSchemaName, "omgidl", scan_omgidl_schema());
  channel_ = writer_.add_channel(schema, TopicTraits<comap_msg_Scan>::name, "cdr");
}

void ScanLogWriter::write(const scan::ScanRecord& record) {
  const WireScan wire(record);
  const auto bytes = encode_cdr(&wire.msg(), &comap_msg_Scan_desc);
  const auto stamp = static_cast<std::uint64_t>(to_nanoseconds(record.stamp));
  writer_.write(channel_, sequence_++, stamp, stamp, bytes.data(), bytes.size());
}

ScanLogReader::ScanLogReader(const std::string& path) : reader_(path) {}

ScanSample ScanLogReader::next() {
  log::McapMessage message;
  while (reader_.next(message)) {
    const auto& channel = reader_.channels().at(message.channel_id);
    if (channel.topic != TopicTraits<comap_msg_Scan>::name) continue;
    if (channel.message_encoding != "cdr")
      throw log::McapError(reader_.path(), message.record_offset,
                           "channel " + channel.topic + " has encoding '" +
                               channel.message_encoding + "', expected cdr");
    try {
      auto sample = decode_cdr(message.data.data(), message.data.size(), &comap_msg_Scan_desc);
      return ScanSample(static_cast<comap_msg_Scan*>(sample.release()),
                        SampleDeleter{&comap_msg_Scan_desc});
    } catch (const CdrError& e) {
      throw log::McapError(reader_.path(), message.record_offset,
                           "message " + std::to_string(message.sequence) + " is not a Scan",
                           e.what());
    }
  }
  return nullptr;
}

std::size_t count_scans(const std::string& path) {
  ScanLogReader reader(path);
  std::size_t n = 0;
  while (reader.next()) ++n;
  return n;
}

}  // namespace comap::dds
