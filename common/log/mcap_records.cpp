#include "log/mcap_records.h"

#include <zlib.h>

#include <limits>

namespace comap::log {

McapError::McapError(const std::string& path, std::uint64_t offset, const std::string& problem,
                     const std::string& detail)
    : std::runtime_error(path + ": " + problem + " at offset " + std::to_string(offset) +
                         (detail.empty() ? std::string() : ": " + detail)),
      path_(path),
      offset_(offset) {}

namespace mcap {

const char* opcode_name(std::uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader:
      return "Header";
    case Opcode::kFooter:
      return "Footer";
    case Opcode::kSchema:
      return "Schema";
    case Opcode::kChannel:
      return "Channel";
    case Opcode::kMessage:
      return "Message";
    case Opcode::kChunk:
      return "Chunk";
    case Opcode::kMessageIndex:
      return "MessageIndex";
    case Opcode::kChunkIndex:
      return "ChunkIndex";
    case Opcode::kAttachment:
      return "Attachment";
    case Opcode::kAttachmentIndex:
      return "AttachmentIndex";
    case Opcode::kStatistics:
      return "Statistics";
    case Opcode::kMetadata:
      return "Metadata";
    case Opcode::kMetadataIndex:
      return "MetadataIndex";
    case Opcode::kSummaryOffset:
      return "SummaryOffset";
    case Opcode::kDataEnd:
      return "DataEnd";
  }
  return "unknown";
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  // zlib takes uInt lengths; feed large buffers in pieces.
  constexpr std::size_t kStep = std::numeric_limits<uInt>::max() / 2;
  uLong c = crc;
  while (size > 0) {
    const std::size_t n = size < kStep ? size : kStep;
    c = ::crc32(c, data, static_cast<uInt>(n));
    data += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(c);
}

void put_u8(std::vector<std::uint8_t>& out, std::uint8_t v) { out.push_back(v); }

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void put_string(std::vector<std::uint8_t>& out, std::string_view s) {
  if (s.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("MCAP string longer than 4 GiB");
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}

void put_string_map(std::vector<std::uint8_t>& out, const std::map<std::string, std::string>& m) {
  const std::size_t length_at = out.size();
  put_u32(out, 0);
  for (const auto& [key, value] : m) {
    put_string(out, key);
    put_string(out, value);
  }
  const std::uint64_t length = out.size() - length_at - 4;
  if (length > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("MCAP map longer than 4 GiB");
  for (int i = 0; i < 4; ++i) out[length_at + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

void put_record(std::vector<std::uint8_t>& out, Opcode opcode,
                const std::vector<std::uint8_t>& content) {
  put_u8(out, static_cast<std::uint8_t>(opcode));
  put_u64(out, content.size());
  out.insert(out.end(), content.begin(), content.end());
}

std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void ByteCursor::need(std::uint64_t n, const char* field) const {
  if (n > remaining())
    throw FieldError(std::string("field ") + field + " needs " + std::to_string(n) + " bytes, " +
                     std::to_string(remaining()) + " left in the record");
}

std::uint8_t ByteCursor::u8(const char* field) {
  need(1, field);
  return data_[pos_++];
}

std::uint16_t ByteCursor::u16(const char* field) {
  need(2, field);
  pos_ += 2;
  return get_u16(data_ + pos_ - 2);
}

std::uint32_t ByteCursor::u32(const char* field) {
  need(4, field);
  pos_ += 4;
  return get_u32(data_ + pos_ - 4);
}

std::uint64_t ByteCursor::u64(const char* field) {
  need(8, field);
  pos_ += 8;
  return get_u64(data_ + pos_ - 8);
}

const std::uint8_t* ByteCursor::take(std::size_t n, const char* field) {
  need(n, field);
  pos_ += n;
  return data_ + pos_ - n;
}

std::string ByteCursor::string(const char* field) {
  const std::uint32_t n = u32(field);
  const std::uint8_t* p = take(n, field);
  return std::string(reinterpret_cast<const char*>(p), n);
}

std::map<std::string, std::string> ByteCursor::string_map(const char* field) {
  const std::uint32_t n = u32(field);
  ByteCursor entries(take(n, field), n);
  std::map<std::string, std::string> m;
  while (entries.remaining() > 0) {
    std::string key = entries.string(field);
    m[std::move(key)] = entries.string(field);
  }
  return m;
}

}  // namespace mcap
}  // namespace comap::log
