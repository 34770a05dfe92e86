#include "log/mcap_writer.h"

#include <zstd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace comap::log {

using mcap::Opcode;
using mcap::put_string;
using mcap::put_u16;
using mcap::put_u32;
using mcap::put_u64;
using mcap::put_u8;

struct McapWriter::File {
  std::FILE* fp = nullptr;
  ZSTD_CCtx* zstd = nullptr;  // reused across chunks: creating one per chunk is costly

  ~File() {
    if (fp) std::fclose(fp);
    ZSTD_freeCCtx(zstd);
  }
};

// The chunk being filled: its uncompressed records and, per channel, the MessageIndex entries
// (log_time, offset of the Message record inside `records`), spec "Message Index".
struct McapWriter::ChunkState {
  std::vector<std::uint8_t> records;
  std::vector<std::uint8_t> compressed;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;
  std::uint64_t start_time = 0;
  std::uint64_t end_time = 0;
  std::uint64_t message_count = 0;
};

namespace {

// Spec "Serialization": Map<uint16, uint64> = uint32 byte length + (uint16, uint64) entries.
void put_u16_u64_map(std::vector<std::uint8_t>& out,
                     const std::map<std::uint16_t, std::uint64_t>& m) {
  put_u32(out, static_cast<std::uint32_t>(m.size() * (2 + 8)));
  for (const auto& [key, value] : m) {
    put_u16(out, key);
    put_u64(out, value);
  }
}

std::string_view compression_name(McapCompression c) {
  return c == McapCompression::kZstd ? "zstd" : "";  // spec: "" = uncompressed
}

}  // namespace

McapWriter::McapWriter(std::string path, McapWriterOptions options)
    : path_(std::move(path)),
      options_(std::move(options)),
      file_(std::make_unique<File>()),
      chunk_(std::make_unique<ChunkState>()) {
  if (options_.chunk_size == 0) throw std::invalid_argument("McapWriter: chunk_size must be > 0");
  file_->fp = std::fopen(path_.c_str(), "wb");
  if (!file_->fp) throw McapError(path_, 0, "cannot open for writing", std::strerror(errno));
  if (options_.compression == McapCompression::kZstd) {
    file_->zstd = ZSTD_createCCtx();
    if (!file_->zstd) throw McapError(path_, 0, "cannot create a zstd compression context");
  }
  std::vector<std::uint8_t> bytes(mcap::kMagic.begin(), mcap::kMagic.end());
  std::vector<std::uint8_t> header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  mcap::put_record(bytes, Opcode::kHeader, header);
  write_file(bytes);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; callers who care about the result call close().
  }
}

void McapWriter::require_open(const char* what) const {
  if (!file_)
    throw std::logic_error(std::string("McapWriter::") + what + " after close() or a write error");
}

void McapWriter::write_file(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  if (std::fwrite(data, 1, size, file_->fp) != size) {
    const int error = errno;
    file_.reset();  // the tail is half-written: later calls must not add to it
    throw McapError(path_, offset_, "write failed", std::strerror(error));
  }
  if (in_data_section_) data_crc_ = mcap::crc32(data, size, data_crc_);
  offset_ += size;
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  require_open("add_schema");
  McapSchema schema;
  schema.name = std::string(name);
  schema.encoding = std::string(encoding);
  schema.data.assign(data.begin(), data.end());
  for (const McapSchema& s : schemas_)
    if (s.name == schema.name && s.encoding == schema.encoding && s.data == schema.data)
      return s.id;
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("McapWriter: more than 65535 schemas");
  schema.id = static_cast<std::uint16_t>(schemas_.size() + 1);  // spec: schema id 0 is reserved

  // Written straight into the data section, ahead of any chunk that uses it, so that a forward
  // reader knows it before the first message (spec "Schema": must precede its channels).
  std::vector<std::uint8_t> content;
  put_u16(content, schema.id);
  put_string(content, name);
  put_string(content, encoding);
  put_string(content, data);  // uint32 length-prefixed bytes, the same layout as a String
  std::vector<std::uint8_t> record;
  mcap::put_record(record, Opcode::kSchema, content);
  write_file(record);
  schemas_.push_back(std::move(schema));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  require_open("add_channel");
  if (schema_id > schemas_.size())
    throw std::invalid_argument("McapWriter::add_channel: unknown schema id " +
                                std::to_string(schema_id));
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("McapWriter: more than 65535 channels");
  McapChannel channel;
  channel.id = static_cast<std::uint16_t>(channels_.size() + 1);
  channel.schema_id = schema_id;
  channel.topic = std::string(topic);
  channel.message_encoding = std::string(message_encoding);
  channel.metadata = metadata;

  std::vector<std::uint8_t> content;
  put_u16(content, channel.id);
  put_u16(content, channel.schema_id);
  put_string(content, channel.topic);
  put_string(content, channel.message_encoding);
  mcap::put_string_map(content, channel.metadata);
  std::vector<std::uint8_t> record;
  mcap::put_record(record, Opcode::kChannel, content);
  write_file(record);
  channel_message_counts_[channel.id] = 0;
  channels_.push_back(std::move(channel));
  return channels_.back().id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  require_open("write");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("McapWriter::write: unknown channel id " +
                                std::to_string(channel_id));
  if (size > 0 && data == nullptr)
    throw std::invalid_argument("McapWriter::write: null data with non-zero size");

  ChunkState& chunk = *chunk_;
  chunk.index[channel_id].emplace_back(log_time_ns, chunk.records.size());
  put_u8(chunk.records, static_cast<std::uint8_t>(Opcode::kMessage));
  put_u64(chunk.records, mcap::kMessageFixedSize + size);
  put_u16(chunk.records, channel_id);
  put_u32(chunk.records, sequence);
  put_u64(chunk.records, log_time_ns);
  put_u64(chunk.records, publish_time_ns);
  chunk.records.insert(chunk.records.end(), data, data + size);

  if (chunk.message_count == 0 || log_time_ns < chunk.start_time) chunk.start_time = log_time_ns;
  if (chunk.message_count == 0 || log_time_ns > chunk.end_time) chunk.end_time = log_time_ns;
  ++chunk.message_count;

  if (message_count_ == 0 || log_time_ns < message_start_time_) message_start_time_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > message_end_time_) message_end_time_ = log_time_ns;
  ++message_count_;
  ++channel_message_counts_[channel_id];

  if (chunk.records.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  ChunkState& chunk = *chunk_;
  if (chunk.message_count == 0) return;

  // Spec "Chunk": uncompressed_crc is the CRC of the uncompressed `records` field.
  const std::uint32_t crc = mcap::crc32(chunk.records.data(), chunk.records.size());
  const std::uint8_t* payload = chunk.records.data();
  std::size_t payload_size = chunk.records.size();
  if (options_.compression == McapCompression::kZstd) {
    chunk.compressed.resize(ZSTD_compressBound(chunk.records.size()));
    const std::size_t n =
        ZSTD_compressCCtx(file_->zstd, chunk.compressed.data(), chunk.compressed.size(),
                          chunk.records.data(), chunk.records.size(), ZSTD_CLEVEL_DEFAULT);
    if (ZSTD_isError(n))
      throw McapError(path_, offset_, "zstd compression failed", ZSTD_getErrorName(n));
    payload = chunk.compressed.data();
    payload_size = n;
  }
  const std::string_view compression = compression_name(options_.compression);

  std::vector<std::uint8_t> head;
  put_u64(head, chunk.start_time);
  put_u64(head, chunk.end_time);
  put_u64(head, chunk.records.size());
  put_u32(head, crc);
  put_string(head, compression);
  put_u64(head, payload_size);  // `records` is uint64 length-prefixed

  const std::uint64_t chunk_start = offset_;
  std::vector<std::uint8_t> prefix;
  put_u8(prefix, static_cast<std::uint8_t>(Opcode::kChunk));
  put_u64(prefix, head.size() + payload_size);
  write_file(prefix);
  write_file(head);
  write_file(payload, payload_size);
  const std::uint64_t chunk_length = offset_ - chunk_start;

  // Spec "Message Index": one record per channel with messages, right after the chunk.
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  const std::uint64_t index_start = offset_;
  for (const auto& [channel_id, entries] : chunk.index) {
    std::vector<std::uint8_t> content;
    put_u16(content, channel_id);
    put_u32(content, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [log_time, offset] : entries) {
      put_u64(content, log_time);
      put_u64(content, offset);
    }
    std::vector<std::uint8_t> record;
    mcap::put_record(record, Opcode::kMessageIndex, content);
    index_offsets[channel_id] = offset_;
    write_file(record);
  }

  // Hand the whole chunk and its index to the OS now, so that a process killed later leaves a
  // file that reads forward up to this chunk.
  if (std::fflush(file_->fp) != 0) {
    const int error = errno;
    file_.reset();
    throw McapError(path_, offset_, "write failed", std::strerror(error));
  }

  // Spec "Chunk Index", kept for the summary.
  std::vector<std::uint8_t> content;
  put_u64(content, chunk.start_time);
  put_u64(content, chunk.end_time);
  put_u64(content, chunk_start);
  put_u64(content, chunk_length);
  put_u16_u64_map(content, index_offsets);
  put_u64(content, offset_ - index_start);
  put_string(content, compression);
  put_u64(content, payload_size);
  put_u64(content, chunk.records.size());
  std::vector<std::uint8_t> record;
  mcap::put_record(record, Opcode::kChunkIndex, content);
  chunk_indexes_.push_back(std::move(record));

  chunk.records.clear();
  chunk.index.clear();
  chunk.message_count = 0;
  chunk.start_time = chunk.end_time = 0;
}

void McapWriter::write_summary_and_footer() {
  // Spec "Data End": the data section CRC covers every byte before this record, the leading
  // magic and the Header included (as the reference writers compute it).
  std::vector<std::uint8_t> data_end;
  put_u32(data_end, data_crc_);
  std::vector<std::uint8_t> record;
  mcap::put_record(record, Opcode::kDataEnd, data_end);
  in_data_section_ = false;
  write_file(record);

  // Spec "Summary Section": records grouped by opcode, each group located by a SummaryOffset.
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> summary;
  std::vector<std::uint8_t> offsets;
  auto group = [&](Opcode opcode, std::uint64_t begin) {
    if (summary.size() == begin) return;
    std::vector<std::uint8_t> content;
    put_u8(content, static_cast<std::uint8_t>(opcode));
    put_u64(content, summary_start + begin);
    put_u64(content, summary.size() - begin);
    mcap::put_record(offsets, Opcode::kSummaryOffset, content);
  };

  std::size_t begin = summary.size();
  for (const McapSchema& s : schemas_) {
    std::vector<std::uint8_t> content;
    put_u16(content, s.id);
    put_string(content, s.name);
    put_string(content, s.encoding);
    put_u32(content, static_cast<std::uint32_t>(s.data.size()));
    content.insert(content.end(), s.data.begin(), s.data.end());
    mcap::put_record(summary, Opcode::kSchema, content);
  }
  group(Opcode::kSchema, begin);

  begin = summary.size();
  for (const McapChannel& c : channels_) {
    std::vector<std::uint8_t> content;
    put_u16(content, c.id);
    put_u16(content, c.schema_id);
    put_string(content, c.topic);
    put_string(content, c.message_encoding);
    mcap::put_string_map(content, c.metadata);
    mcap::put_record(summary, Opcode::kChannel, content);
  }
  group(Opcode::kChannel, begin);

  // Spec "Statistics": the Channel records above must precede it.
  begin = summary.size();
  {
    std::vector<std::uint8_t> content;
    put_u64(content, message_count_);
    put_u16(content, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(content, static_cast<std::uint32_t>(channels_.size()));
    put_u32(content, 0);  // attachments
    put_u32(content, 0);  // metadata
    put_u32(content, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put_u64(content, message_start_time_);
    put_u64(content, message_end_time_);
    put_u16_u64_map(content, channel_message_counts_);
    mcap::put_record(summary, Opcode::kStatistics, content);
  }
  group(Opcode::kStatistics, begin);

  begin = summary.size();
  for (const auto& chunk_index : chunk_indexes_)
    summary.insert(summary.end(), chunk_index.begin(), chunk_index.end());
  group(Opcode::kChunkIndex, begin);

  // Spec "Footer": summary_crc covers the summary and summary offset sections and the footer up
  // to (not including) the CRC field itself.
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  summary.insert(summary.end(), offsets.begin(), offsets.end());
  put_u8(summary, static_cast<std::uint8_t>(Opcode::kFooter));
  put_u64(summary, mcap::kFooterContentSize);
  put_u64(summary, summary_start);
  put_u64(summary, summary_offset_start);
  put_u32(summary, mcap::crc32(summary.data(), summary.size()));
  summary.insert(summary.end(), mcap::kMagic.begin(), mcap::kMagic.end());
  write_file(summary);
}

void McapWriter::close() {
  if (!file_) return;
  // Whatever happens below, the writer ends closed: a second close() (or the destructor) must
  // not append to a half-written tail.
  struct CloseOnExit {
    std::unique_ptr<File>& file;
    ~CloseOnExit() { file.reset(); }
  } close_on_exit{file_};
  flush_chunk();
  write_summary_and_footer();
  std::FILE* fp = std::exchange(file_->fp, nullptr);
  if (std::fclose(fp) != 0) throw McapError(path_, offset_, "close failed", std::strerror(errno));
}

}  // namespace comap::log
