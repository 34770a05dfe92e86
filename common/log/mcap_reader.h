#pragma once
// Reads an MCAP file (https://mcap.dev/spec) forward, record by record, without needing the
// summary: a log cut short by a crash yields every message of its whole chunks and then fails
// loudly. Every length is checked against the file, every non-zero CRC (chunk, data section,
// summary) is verified, and MessageIndex entries are checked against the chunk they index.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "log/mcap_records.h"

namespace comap::log {

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
  // File offset of the Message record, or, when in_chunk, of the Chunk record that holds it;
  // offset_in_chunk is then the Message's offset in the uncompressed records (what a
  // MessageIndex entry stores).
  std::uint64_t record_offset = 0;
  bool in_chunk = false;
  std::uint64_t offset_in_chunk = 0;
};

class McapReader {
 public:
  // Opens `path` and checks the leading magic and the Header. Throws McapError.
  explicit McapReader(std::string path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  const std::string& path() const { return path_; }
  const McapHeader& header() const { return header_; }
  // Schemas and channels met so far; a message's channel is always among them when next()
  // returns it.
  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }

  // The next message in file order. Returns false only once the whole file, through the Footer
  // and the trailing magic, has checked out. Throws McapError on corruption or truncation, and
  // again on every later call.
  bool next(McapMessage& out);

 private:
  enum class Section { kData, kSummary, kDone };
  struct ChunkMessage {
    std::uint64_t record_offset;  // in chunk_records_
    std::uint16_t channel_id;
    std::uint32_t sequence;
    std::uint64_t log_time;
    std::uint64_t publish_time;
    std::size_t data_offset;
    std::size_t data_size;
  };
  struct File;

  bool read_record(McapMessage& out);
  void read_exact(std::uint8_t* dst, std::size_t n);
  void read_content(std::uint64_t n);
  void skip(std::uint64_t n);

  void add_schema(const std::uint8_t* content, std::size_t size);
  void add_channel(const std::uint8_t* content, std::size_t size);
  void read_chunk(std::uint64_t at);
  void decompress_zstd(const std::uint8_t* src, std::size_t size, std::uint64_t uncompressed_size,
                       std::uint64_t at);
  void check_message_index(std::uint64_t at);
  void read_footer(std::uint64_t at, std::uint64_t length);

  std::string path_;
  std::unique_ptr<File> file_;
  std::uint64_t file_size_ = 0;
  std::uint64_t offset_ = 0;  // of the next byte to read
  McapHeader header_;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;

  Section section_ = Section::kData;
  std::uint32_t crc_ = 0;  // running CRC of the current section (data, then summary)
  std::uint64_t summary_start_ = 0;
  std::optional<std::uint64_t> first_summary_offset_;
  std::optional<McapError> error_;

  std::vector<std::uint8_t> content_;  // the current record's content
  std::vector<std::uint8_t> chunk_records_;
  std::vector<ChunkMessage> chunk_messages_;
  std::size_t next_chunk_message_ = 0;
  std::uint64_t chunk_offset_ = 0;
  bool after_chunk_ = false;  // only MessageIndex records since the last chunk
};

}  // namespace comap::log
