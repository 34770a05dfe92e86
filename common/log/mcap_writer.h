#pragma once
// Writes an indexed, chunked MCAP file (https://mcap.dev/spec) in one forward pass:
//   Magic Header [Schema|Channel|Chunk MessageIndex*]* DataEnd
//   Schema* Channel* Statistics ChunkIndex* SummaryOffset* Footer Magic
// so that the standard tools (mcap CLI, Foxglove, @mcap/core) can list and decode it, and a
// file cut short by a crash still reads forward up to its last whole chunk.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "log/mcap_records.h"

namespace comap::log {

enum class McapCompression { kNone, kZstd };

struct McapWriterOptions {
  std::string profile;            // spec "Header": empty or a well-known / "x-" profile
  std::string library = "comap";  // free-form writer identification
  McapCompression compression = McapCompression::kZstd;
  std::uint64_t chunk_size = 1 << 20;  // a chunk is closed once its records reach this size
};

class McapWriter {
 public:
  // Creates (truncates) `path` and writes the magic and the Header. Throws McapError.
  McapWriter(std::string path, McapWriterOptions options = {});
  // Closes the file if close() was not called; errors are swallowed here, so call close() to
  // see them.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Returns the id (from 1) of a schema; an identical earlier schema keeps its id.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  // Returns a new channel id (from 1). `schema_id` is 0 or an id from add_schema().
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // Appends one message to the current chunk; throws std::invalid_argument on an unknown
  // channel, McapError on an I/O failure (after which the writer is closed and the file holds
  // what a reader can recover up to the last whole chunk).
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  // Flushes the last chunk, writes DataEnd, the summary and the Footer. Idempotent.
  void close();

  const std::string& path() const { return path_; }

 private:
  struct ChunkState;
  struct File;

  void write_file(const std::uint8_t* data, std::size_t size);
  void write_file(const std::vector<std::uint8_t>& bytes) {
    write_file(bytes.data(), bytes.size());
  }
  void flush_chunk();
  void write_summary_and_footer();
  void require_open(const char* what) const;

  std::string path_;
  McapWriterOptions options_;
  std::unique_ptr<File> file_;
  std::uint64_t offset_ = 0;    // bytes written so far
  std::uint32_t data_crc_ = 0;  // spec "Data End": CRC of every byte before the DataEnd record
  bool in_data_section_ = true;

  std::vector<McapSchema> schemas_;    // id = index + 1
  std::vector<McapChannel> channels_;  // id = index + 1
  std::unique_ptr<ChunkState> chunk_;
  std::vector<std::vector<std::uint8_t>> chunk_indexes_;  // serialized ChunkIndex records

  // Spec "Statistics".
  std::uint64_t message_count_ = 0;
  std::uint64_t message_start_time_ = 0;
  std::uint64_t message_end_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts_;
};

}  // namespace comap::log
