#include "log/mcap_reader.h"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

namespace comap::log {

using mcap::ByteCursor;
using mcap::Opcode;

struct McapReader::File {
  std::FILE* fp = nullptr;
  ZSTD_DCtx* zstd = nullptr;  // made on the first zstd chunk, reused for the others

  ~File() {
    if (fp) std::fclose(fp);
    ZSTD_freeDCtx(zstd);
  }
};

namespace {

std::string hex(std::uint64_t v, int digits) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%0*llx", digits, static_cast<unsigned long long>(v));
  return buf;
}

std::string hex_bytes(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char buf[4];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, i ? " %02x" : "%02x", p[i]);
    s += buf;
  }
  return s;
}

std::string record_name(std::uint8_t opcode) {
  return std::string(mcap::opcode_name(opcode)) + " (opcode " + hex(opcode, 2) + ")";
}

std::string bytes_left(std::uint64_t needed, std::uint64_t left) {
  return "needs " + std::to_string(needed) + " bytes, " + std::to_string(left) + " left";
}

}  // namespace

McapReader::McapReader(std::string path) : path_(std::move(path)), file_(std::make_unique<File>()) {
  file_->fp = std::fopen(path_.c_str(), "rb");
  if (!file_->fp) throw McapError(path_, 0, "cannot open for reading", std::strerror(errno));
  std::error_code ec;
  file_size_ = std::filesystem::file_size(path_, ec);
  if (ec) throw McapError(path_, 0, "cannot read the file size", ec.message());

  // Spec "Magic", then "Header": the first record after the leading magic.
  if (file_size_ == 0) throw McapError(path_, 0, "empty file", "not an MCAP file");
  std::uint8_t magic[mcap::kMagic.size()];
  if (file_size_ < sizeof magic)
    throw McapError(path_, 0, "truncated magic", bytes_left(sizeof magic, file_size_));
  read_exact(magic, sizeof magic);
  if (!std::equal(std::begin(magic), std::end(magic), mcap::kMagic.begin()))
    throw McapError(path_, 0, "bad magic",
                    "expected " + hex_bytes(mcap::kMagic.data(), mcap::kMagic.size()) + ", found " +
                        hex_bytes(magic, sizeof magic));

  const std::uint64_t at = offset_;
  std::uint8_t prefix[mcap::kRecordPrefixSize];
  if (file_size_ - offset_ < sizeof prefix)
    throw McapError(path_, at, "truncated Header record",
                    bytes_left(sizeof prefix, file_size_ - offset_));
  read_exact(prefix, sizeof prefix);
  if (prefix[0] != static_cast<std::uint8_t>(Opcode::kHeader))
    throw McapError(path_, at, "missing Header record",
                    "found " + record_name(prefix[0]) + " right after the magic");
  const std::uint64_t length = mcap::get_u64(prefix + 1);
  if (length > file_size_ - offset_)
    throw McapError(path_, at, "truncated record",
                    "Header (opcode 0x01) " + bytes_left(length, file_size_ - offset_));
  read_content(length);
  try {
    ByteCursor c(content_.data(), content_.size());
    header_.profile = c.string("profile");
    header_.library = c.string("library");
  } catch (const mcap::FieldError& e) {
    throw McapError(path_, at, "malformed Header record", e.what());
  }
}

McapReader::~McapReader() = default;

void McapReader::read_exact(std::uint8_t* dst, std::size_t n) {
  // Callers have checked n against the file size, so a short read is an I/O fault or a file
  // that shrank under us.
  if (n > 0 && std::fread(dst, 1, n, file_->fp) != n)
    throw McapError(
        path_, offset_, "read failed",
        std::ferror(file_->fp) ? std::strerror(errno) : "the file shrank while reading");
  if (section_ != Section::kDone) crc_ = mcap::crc32(dst, n, crc_);
  offset_ += n;
}

void McapReader::read_content(std::uint64_t n) {
  content_.resize(n);
  read_exact(content_.data(), n);
}

void McapReader::skip(std::uint64_t n) {
  // Read rather than seek: the skipped bytes still count towards the section CRC.
  std::uint8_t buf[1 << 16];
  while (n > 0) {
    const std::size_t step = n < sizeof buf ? n : sizeof buf;
    read_exact(buf, step);
    n -= step;
  }
}

bool McapReader::next(McapMessage& out) {
  if (error_) throw *error_;
  try {
    while (true) {
      if (next_chunk_message_ < chunk_messages_.size()) {
        const ChunkMessage& m = chunk_messages_[next_chunk_message_++];
        out.channel_id = m.channel_id;
        out.sequence = m.sequence;
        out.log_time_ns = m.log_time;
        out.publish_time_ns = m.publish_time;
        out.data.assign(chunk_records_.begin() + m.data_offset,
                        chunk_records_.begin() + m.data_offset + m.data_size);
        out.record_offset = chunk_offset_;
        out.in_chunk = true;
        out.offset_in_chunk = m.record_offset;
        return true;
      }
      if (section_ == Section::kDone) return false;
      if (read_record(out)) return true;
    }
  } catch (const McapError& e) {
    error_ = e;
    throw;
  }
}

bool McapReader::read_record(McapMessage& out) {
  const std::uint64_t at = offset_;
  const std::uint32_t crc_before = crc_;
  const std::uint64_t left = file_size_ - offset_;
  if (left == 0)
    throw McapError(path_, at, "truncated file",
                    section_ == Section::kData ? "it ends before the DataEnd record"
                                               : "it ends before the Footer record");
  std::uint8_t prefix[mcap::kRecordPrefixSize];
  if (left < sizeof prefix)
    throw McapError(path_, at, "truncated record",
                    "the record header " + bytes_left(sizeof prefix, left));
  read_exact(prefix, sizeof prefix);
  const std::uint8_t opcode = prefix[0];
  const std::uint64_t length = mcap::get_u64(prefix + 1);
  if (length > file_size_ - offset_)
    throw McapError(path_, at, "truncated record",
                    record_name(opcode) + " " + bytes_left(length, file_size_ - offset_));
  const auto op = static_cast<Opcode>(opcode);
  if (op != Opcode::kMessageIndex) after_chunk_ = false;

  if (op == Opcode::kFooter) {
    read_footer(at, length);
    return false;
  }
  if (section_ == Section::kSummary) {
    // Summary records only repeat or index what the data section held; the summary CRC in the
    // Footer covers them.
    if (op == Opcode::kSummaryOffset && !first_summary_offset_) first_summary_offset_ = at;
    skip(length);
    return false;
  }

  try {
    switch (op) {
      case Opcode::kHeader:
        throw McapError(path_, at, "unexpected second Header record");
      case Opcode::kSchema:
        read_content(length);
        add_schema(content_.data(), content_.size());
        return false;
      case Opcode::kChannel:
        read_content(length);
        add_channel(content_.data(), content_.size());
        return false;
      case Opcode::kMessage: {
        read_content(length);
        ByteCursor c(content_.data(), content_.size());
        const std::uint16_t channel_id = c.u16("channel_id");
        const std::uint32_t sequence = c.u32("sequence");
        const std::uint64_t log_time = c.u64("log_time");
        const std::uint64_t publish_time = c.u64("publish_time");
        if (!channels_.count(channel_id))
          throw McapError(
              path_, at, "Message on an undefined channel",
              "channel " + std::to_string(channel_id) + " has no Channel record before it");
        out.channel_id = channel_id;
        out.sequence = sequence;
        out.log_time_ns = log_time;
        out.publish_time_ns = publish_time;
        out.data.assign(content_.begin() + static_cast<std::ptrdiff_t>(c.position()),
                        content_.end());
        out.record_offset = at;
        out.in_chunk = false;
        out.offset_in_chunk = 0;
        return true;
      }
      case Opcode::kChunk:
        read_content(length);
        read_chunk(at);
        return false;
      case Opcode::kMessageIndex:
        read_content(length);
        check_message_index(at);
        return false;
      case Opcode::kDataEnd: {
        // Spec "Data End": the CRC covers every byte of the file before this record.
        read_content(length);
        ByteCursor c(content_.data(), content_.size());
        const std::uint32_t stored = c.u32("data_section_crc");
        if (stored != 0 && stored != crc_before)
          throw McapError(path_, at, "data section CRC mismatch",
                          "DataEnd stores " + hex(stored, 8) + ", the bytes before it give " +
                              hex(crc_before, 8));
        section_ = Section::kSummary;
        summary_start_ = offset_;
        crc_ = 0;
        return false;
      }
      default:
        // Attachments, metadata, records a newer spec or an application adds: the spec says to
        // skip what we do not use.
        skip(length);
        return false;
    }
  } catch (const mcap::FieldError& e) {
    throw McapError(path_, at, "malformed " + record_name(opcode) + " record", e.what());
  }
}

void McapReader::add_schema(const std::uint8_t* content, std::size_t size) {
  ByteCursor c(content, size);
  McapSchema s;
  s.id = c.u16("id");
  s.name = c.string("name");
  s.encoding = c.string("encoding");
  const std::uint32_t n = c.u32("data length");
  const std::uint8_t* data = c.take(n, "data");
  s.data.assign(data, data + n);
  if (s.id == 0) return;  // spec "Schema": id 0 is invalid and readers ignore it
  const auto it = schemas_.find(s.id);
  if (it != schemas_.end() && !(it->second == s))
    throw mcap::FieldError("schema " + std::to_string(s.id) +
                           " redefined differently (records sharing an id must be identical)");
  schemas_[s.id] = std::move(s);
}

void McapReader::add_channel(const std::uint8_t* content, std::size_t size) {
  ByteCursor c(content, size);
  McapChannel ch;
  ch.id = c.u16("id");
  ch.schema_id = c.u16("schema_id");
  ch.topic = c.string("topic");
  ch.message_encoding = c.string("message_encoding");
  ch.metadata = c.string_map("metadata");
  if (ch.schema_id != 0 && !schemas_.count(ch.schema_id))
    throw mcap::FieldError("channel " + std::to_string(ch.id) + " refers to schema " +
                           std::to_string(ch.schema_id) +
                           ", which no Schema record defined before it");
  const auto it = channels_.find(ch.id);
  if (it != channels_.end() && !(it->second == ch))
    throw mcap::FieldError("channel " + std::to_string(ch.id) +
                           " redefined differently (records sharing an id must be identical)");
  channels_[ch.id] = std::move(ch);
}

void McapReader::read_chunk(std::uint64_t at) {
  ByteCursor c(content_.data(), content_.size());
  const std::uint64_t start_time = c.u64("message_start_time");
  const std::uint64_t end_time = c.u64("message_end_time");
  const std::uint64_t uncompressed_size = c.u64("uncompressed_size");
  const std::uint32_t stored_crc = c.u32("uncompressed_crc");
  const std::string compression = c.string("compression");
  const std::uint64_t records_size = c.u64("records length");
  const std::uint8_t* records = c.take(records_size, "records");

  chunk_messages_.clear();
  next_chunk_message_ = 0;
  chunk_offset_ = at;
  if (compression.empty()) {
    if (records_size != uncompressed_size)
      throw McapError(path_, at, "corrupt uncompressed Chunk",
                      "uncompressed_size is " + std::to_string(uncompressed_size) +
                          " but it holds " + std::to_string(records_size) + " record bytes");
    chunk_records_.assign(records, records + records_size);
  } else if (compression == "zstd") {
    decompress_zstd(records, records_size, uncompressed_size, at);
  } else {
    throw McapError(path_, at, "unsupported Chunk compression",
                    "'" + compression + "' (this reader knows zstd and none)");
  }

  // Spec "Chunk": a zero CRC means "not computed"; anything else must match.
  if (stored_crc != 0) {
    const std::uint32_t crc = mcap::crc32(chunk_records_.data(), chunk_records_.size());
    if (crc != stored_crc)
      throw McapError(path_, at, "Chunk CRC mismatch",
                      "stored " + hex(stored_crc, 8) + ", the " +
                          std::to_string(chunk_records_.size()) + " uncompressed bytes give " +
                          hex(crc, 8));
  }

  // Parse every record before yielding any message, so a corrupt chunk yields nothing.
  ByteCursor records_cursor(chunk_records_.data(), chunk_records_.size());
  while (records_cursor.remaining() > 0) {
    const std::size_t rec_at = records_cursor.position();
    auto corrupt = [&](const std::string& what) {
      return McapError(path_, at, "corrupt Chunk",
                       "record at chunk offset " + std::to_string(rec_at) + ": " + what);
    };
    if (records_cursor.remaining() < mcap::kRecordPrefixSize)
      throw corrupt("the record header " +
                    bytes_left(mcap::kRecordPrefixSize, records_cursor.remaining()));
    const std::uint8_t opcode = records_cursor.u8("opcode");
    const std::uint64_t length = records_cursor.u64("length");
    if (length > records_cursor.remaining())
      throw corrupt(record_name(opcode) + " " + bytes_left(length, records_cursor.remaining()));
    const std::uint8_t* content = records_cursor.take(length, "content");
    try {
      switch (static_cast<Opcode>(opcode)) {
        case Opcode::kSchema:
          add_schema(content, length);
          break;
        case Opcode::kChannel:
          add_channel(content, length);
          break;
        case Opcode::kMessage: {
          ByteCursor m(content, length);
          ChunkMessage cm;
          cm.record_offset = rec_at;
          cm.channel_id = m.u16("channel_id");
          cm.sequence = m.u32("sequence");
          cm.log_time = m.u64("log_time");
          cm.publish_time = m.u64("publish_time");
          cm.data_offset = rec_at + mcap::kRecordPrefixSize + m.position();
          cm.data_size = m.remaining();
          if (!channels_.count(cm.channel_id))
            throw corrupt("Message on channel " + std::to_string(cm.channel_id) +
                          ", which no Channel record defined before it");
          if (cm.log_time < start_time || cm.log_time > end_time)
            throw corrupt("Message log_time " + std::to_string(cm.log_time) +
                          " lies outside the chunk's [" + std::to_string(start_time) + ", " +
                          std::to_string(end_time) + "]");
          chunk_messages_.push_back(cm);
          break;
        }
        default:
          break;  // spec: unknown records are skipped
      }
    } catch (const mcap::FieldError& e) {
      throw corrupt("malformed " + record_name(opcode) + ": " + e.what());
    }
  }
  after_chunk_ = true;
}

void McapReader::decompress_zstd(const std::uint8_t* src, std::size_t size,
                                 std::uint64_t uncompressed_size, std::uint64_t at) {
  // Stream into a buffer that grows with the output, capped at uncompressed_size: a corrupt size
  // field must not make us allocate gigabytes up front.
  if (!file_->zstd) file_->zstd = ZSTD_createDCtx();
  if (!file_->zstd) throw McapError(path_, at, "cannot create a zstd decompression context");
  ZSTD_DCtx_reset(file_->zstd, ZSTD_reset_session_only);
  constexpr std::uint64_t kInitial = 1 << 20;
  chunk_records_.resize(std::min(uncompressed_size, kInitial));
  ZSTD_inBuffer in{src, size, 0};
  std::size_t produced = 0;
  std::size_t hint = 1;  // ZSTD_decompressStream returns 0 once a frame is complete
  while (!(in.pos == in.size && hint == 0)) {
    if (produced == chunk_records_.size() && produced < uncompressed_size)
      chunk_records_.resize(std::min<std::uint64_t>(uncompressed_size, 2 * produced));
    ZSTD_outBuffer out{chunk_records_.data(), chunk_records_.size(), produced};
    const std::size_t in_before = in.pos;
    hint = ZSTD_decompressStream(file_->zstd, &out, &in);
    if (ZSTD_isError(hint))
      throw McapError(path_, at, "corrupt zstd data in Chunk", ZSTD_getErrorName(hint));
    const bool progressed = in.pos != in_before || out.pos != produced;
    produced = out.pos;
    if (!progressed)
      throw McapError(path_, at, "corrupt zstd data in Chunk",
                      produced == uncompressed_size
                          ? "it decompresses to more than uncompressed_size (" +
                                std::to_string(uncompressed_size) + " bytes)"
                          : "the compressed records end inside a zstd frame");
  }
  if (produced != uncompressed_size)
    throw McapError(path_, at, "corrupt zstd data in Chunk",
                    "it decompresses to " + std::to_string(produced) +
                        " bytes, uncompressed_size says " + std::to_string(uncompressed_size));
}

void McapReader::check_message_index(std::uint64_t at) {
  ByteCursor c(content_.data(), content_.size());
  const std::uint16_t channel_id = c.u16("channel_id");
  const std::uint32_t n = c.u32("records length");
  if (n % 16 != 0)
    throw mcap::FieldError("records length " + std::to_string(n) +
                           " is not a multiple of 16 (log_time, offset pairs)");
  ByteCursor entries(c.take(n, "records"), n);
  // Spec "Message Index": the records right after a chunk index it; elsewhere there is nothing
  // to check them against.
  if (!after_chunk_) return;
  while (entries.remaining() > 0) {
    const std::uint64_t log_time = entries.u64("log_time");
    const std::uint64_t offset = entries.u64("offset");
    const auto it = std::lower_bound(
        chunk_messages_.begin(), chunk_messages_.end(), offset,
        [](const ChunkMessage& m, std::uint64_t o) { return m.record_offset < o; });
    if (it == chunk_messages_.end() || it->record_offset != offset ||
        it->channel_id != channel_id || it->log_time != log_time)
      throw McapError(path_, at, "MessageIndex does not match its Chunk",
                      "entry (log_time " + std::to_string(log_time) + ", offset " +
                          std::to_string(offset) + ") for channel " + std::to_string(channel_id) +
                          " names no such message in the chunk at offset " +
                          std::to_string(chunk_offset_));
  }
}

void McapReader::read_footer(std::uint64_t at, std::uint64_t length) {
  // Spec "Footer": never extended, so anything but 20 content bytes is malformed.
  if (length != mcap::kFooterContentSize)
    throw McapError(path_, at, "malformed Footer record",
                    "its content is " + std::to_string(length) + " bytes, the spec says " +
                        std::to_string(mcap::kFooterContentSize));
  // Spec "Data Section": its last record MUST be DataEnd; without it the data CRC went unchecked
  // (a damaged DataEnd opcode would otherwise pass unnoticed).
  if (section_ == Section::kData)
    throw McapError(path_, at, "missing DataEnd record", "the Footer follows the data section");
  std::uint8_t fields[mcap::kFooterContentSize];
  read_exact(fields, 16);
  // The summary CRC runs from the summary start through summary_offset_start: crc_ holds it now.
  const std::uint32_t summary_crc_computed = crc_;
  read_exact(fields + 16, 4);
  const std::uint64_t summary_start = mcap::get_u64(fields);
  const std::uint64_t summary_offset_start = mcap::get_u64(fields + 8);
  const std::uint32_t summary_crc = mcap::get_u32(fields + 16);
  if (summary_start != 0 && summary_start != summary_start_)
    throw McapError(path_, at, "Footer summary_start is wrong",
                    "it says " + std::to_string(summary_start) + ", the summary begins at " +
                        std::to_string(summary_start_));
  if (summary_offset_start != 0 &&
      (!first_summary_offset_ || *first_summary_offset_ != summary_offset_start))
    throw McapError(
        path_, at, "Footer summary_offset_start is wrong",
        "it says " + std::to_string(summary_offset_start) +
            ", the first SummaryOffset record is at " +
            (first_summary_offset_ ? std::to_string(*first_summary_offset_) : std::string("none")));
  if (summary_start != 0 && summary_crc != 0 && summary_crc != summary_crc_computed)
    throw McapError(path_, at, "summary CRC mismatch",
                    "the Footer stores " + hex(summary_crc, 8) + ", the summary gives " +
                        hex(summary_crc_computed, 8));
  // Spec "Magic": the file ends with the magic, right after the Footer.
  section_ = Section::kDone;
  const std::uint64_t magic_at = offset_;
  const std::uint64_t left = file_size_ - offset_;
  std::uint8_t magic[mcap::kMagic.size()];
  if (left < sizeof magic)
    throw McapError(path_, magic_at, "truncated trailing magic", bytes_left(sizeof magic, left));
  read_exact(magic, sizeof magic);
  if (!std::equal(std::begin(magic), std::end(magic), mcap::kMagic.begin()))
    throw McapError(path_, magic_at, "bad trailing magic",
                    "expected " + hex_bytes(mcap::kMagic.data(), mcap::kMagic.size()) + ", found " +
                        hex_bytes(magic, sizeof magic));
  if (offset_ != file_size_)
    throw McapError(path_, offset_, "trailing garbage",
                    std::to_string(file_size_ - offset_) + " bytes after the trailing magic");
}

}  // namespace comap::log
