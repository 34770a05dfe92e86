#pragma once
// The pieces of the MCAP format (https://mcap.dev/spec) that the writer and the reader share:
// magic, record opcodes, the record structs comap uses, the error type, and little-endian
// put/get helpers for the spec's "Serialization" section.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace comap::log {

// Anything wrong with an MCAP file: bad magic, truncation, corrupt fields, CRC mismatch, or an
// I/O failure. what() reads "<path>: <problem> at offset <n>[: <detail>]".
class McapError : public std::runtime_error {
 public:
  McapError(const std::string& path, std::uint64_t offset, const std::string& problem,
            const std::string& detail = {});
  const std::string& path() const { return path_; }
  std::uint64_t offset() const { return offset_; }

 private:
  std::string path_;
  std::uint64_t offset_;
};

// Well-known encodings comap uses (spec: well-known schema and message encodings).
inline constexpr std::string_view kSchemaEncodingOmgIdl = "omgidl";
inline constexpr std::string_view kMessageEncodingCdr = "cdr";

struct McapHeader {
  std::string profile;
  std::string library;
};

struct McapSchema {
  std::uint16_t id = 0;  // never 0: the spec reserves it for "no schema"
  std::string name;      // for omgidl, the struct's fully qualified name, e.g. comap::msg::Scan
  std::string encoding;
  std::vector<std::uint8_t> data;

  bool operator==(const McapSchema& o) const {
    return id == o.id && name == o.name && encoding == o.encoding && data == o.data;
  }
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0 = no schema
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;

  bool operator==(const McapChannel& o) const {
    return id == o.id && schema_id == o.schema_id && topic == o.topic &&
           message_encoding == o.message_encoding && metadata == o.metadata;
  }
};

namespace mcap {

// Spec "Magic": 0x89 'M' 'C' 'A' 'P' then the major version '0', then "\r\n".
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Spec "Records": one opcode byte, then a uint64 content length, then the content.
inline constexpr std::size_t kRecordPrefixSize = 1 + 8;

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// "Chunk" (0x06) for known opcodes, "unknown" otherwise; for error messages.
const char* opcode_name(std::uint8_t opcode);

// Spec "Footer": summary_start, summary_offset_start, summary_crc; never extended.
inline constexpr std::size_t kFooterContentSize = 8 + 8 + 4;
// Spec "Message": channel_id, sequence, log_time, publish_time, then the data.
inline constexpr std::size_t kMessageFixedSize = 2 + 4 + 8 + 8;

// CRC-32 (ISO-HDLC, zlib's crc32) as the spec uses for every CRC field; `crc` continues an
// earlier value, 0 starts afresh.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

// Appends in the spec's "Serialization" forms: little-endian integers, String = uint32 length +
// UTF-8 bytes, Map = uint32 byte length + entries.
void put_u8(std::vector<std::uint8_t>& out, std::uint8_t v);
void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v);
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v);
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v);
void put_string(std::vector<std::uint8_t>& out, std::string_view s);
void put_string_map(std::vector<std::uint8_t>& out, const std::map<std::string, std::string>& m);
// Appends `opcode`, the content length and the content.
void put_record(std::vector<std::uint8_t>& out, Opcode opcode,
                const std::vector<std::uint8_t>& content);

std::uint16_t get_u16(const std::uint8_t* p);
std::uint32_t get_u32(const std::uint8_t* p);
std::uint64_t get_u64(const std::uint8_t* p);

// Thrown by ByteCursor when a field runs past the end of its record; the reader turns it into a
// McapError that names the file and the offset.
class FieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bounds-checked reads of one record's content. Every getter names its field so that the error
// says which one was cut short.
class ByteCursor {
 public:
  ByteCursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }

  std::uint8_t u8(const char* field);
  std::uint16_t u16(const char* field);
  std::uint32_t u32(const char* field);
  std::uint64_t u64(const char* field);
  std::string string(const char* field);
  std::map<std::string, std::string> string_map(const char* field);
  // Returns a pointer to the next `n` bytes and steps over them.
  const std::uint8_t* take(std::size_t n, const char* field);

 private:
  void need(std::uint64_t n, const char* field) const;

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace mcap
}  // namespace comap::log
