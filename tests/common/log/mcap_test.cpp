#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "log/mcap_reader.h"
#include "log/mcap_records.h"
#include "log/mcap_writer.h"

namespace comap::log {
namespace mcap_test {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

struct Written {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::uint64_t publish_time;
  Bytes data;
};

Bytes read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_file(const fs::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// Reads every message; stops at the first McapError, which it hands back.
std::vector<McapMessage> read_until_error(const std::string& path, std::string* error) {
  std::vector<McapMessage> messages;
  try {
    McapReader reader(path);
    McapMessage m;
    while (reader.next(m)) messages.push_back(m);
  } catch (const McapError& e) {
    *error = e.what();
  }
  return messages;
}

std::vector<McapMessage> read_all(const std::string& path) {
  McapReader reader(path);
  std::vector<McapMessage> messages;
  McapMessage m;
  while (reader.next(m)) messages.push_back(m);
  EXPECT_FALSE(reader.next(m)) << "next() stays false once the file is done";
  return messages;
}

void expect_same(const Written& w, const McapMessage& m, std::size_t i) {
  ASSERT_EQ(m.channel_id, w.channel_id) << "message " << i;
  ASSERT_EQ(m.sequence, w.sequence) << "message " << i;
  ASSERT_EQ(m.log_time_ns, w.log_time) << "message " << i;
  ASSERT_EQ(m.publish_time_ns, w.publish_time) << "message " << i;
  ASSERT_EQ(m.data, w.data) << "message " << i;
}

// Top-level records after the leading magic, as (opcode, offset, content length).
struct TopRecord {
  std::uint8_t opcode;
  std::size_t offset;
  std::uint64_t length;
};
std::vector<TopRecord> top_records(const Bytes& file) {
  std::vector<TopRecord> records;
  std::size_t at = mcap::kMagic.size();
  while (at + mcap::kRecordPrefixSize <= file.size() - mcap::kMagic.size()) {
    const std::uint64_t length = mcap::get_u64(&file[at + 1]);
    records.push_back({file[at], at, length});
    at += mcap::kRecordPrefixSize + length;
  }
  return records;
}

class McapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::path(::testing::TempDir()) / "comap_mcap_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // Three schemas, four channels, `count` messages of random size (a few of 150 KB), with
  // log times that mostly increase but sometimes step back, as merged sensor streams do.
  std::vector<Written> write_log(const std::string& path, McapWriterOptions options,
                                 std::size_t count, std::size_t max_size, std::uint32_t seed,
                                 std::size_t big_every = 0) {
    std::mt19937 rng(seed);
    McapWriter writer(path, options);
    const auto scan =
        writer.add_schema("comap::msg::Scan", kSchemaEncodingOmgIdl,
                          "module comap { module msg { struct Scan { uint32 seq; }; }; };");
    const auto status =
        writer.add_schema("comap::msg::Status", kSchemaEncodingOmgIdl,
                          "module comap { module msg { struct Status { uint8 s; }; }; };");
    const auto task =
        writer.add_schema("comap::msg::Task", kSchemaEncodingOmgIdl,
                          "module comap { module msg { struct Task { uint16 t; }; }; };");
    EXPECT_EQ(writer.add_schema("comap::msg::Scan", kSchemaEncodingOmgIdl,
                                "module comap { module msg { struct Scan { uint32 seq; }; }; };"),
              scan)
        << "an identical schema keeps its id";
    const std::uint16_t channels[] = {
        writer.add_channel(scan, "comap/scan", kMessageEncodingCdr, {{"robot", "slave1"}}),
        writer.add_channel(scan, "comap/scan", kMessageEncodingCdr, {{"robot", "slave2"}}),
        writer.add_channel(status, "comap/status", kMessageEncodingCdr),
        writer.add_channel(task, "comap/task", kMessageEncodingCdr, {{"a", "1"}, {"b", ""}}),
    };
    std::vector<Written> written;
    std::uint64_t t = 1'700'000'000'000'000'000ull;
    std::uniform_int_distribution<std::size_t> size_dist(0, max_size);
    std::uniform_int_distribution<int> byte(0, 255);
    for (std::size_t i = 0; i < count; ++i) {
      Written w;
      w.channel_id = channels[rng() % 4];
      w.sequence = static_cast<std::uint32_t>(i);
      t += rng() % 50'000'000;
      w.log_time = t - (rng() % 8 == 0 ? rng() % 20'000'000 : 0);
      w.publish_time = w.log_time - rng() % 1000;
      const std::size_t size = big_every && i % big_every == 0 ? 150 * 1024 : size_dist(rng);
      w.data.resize(size);
      // Half random, half runs: compressible like real range images, not all noise.
      for (std::size_t k = 0; k < size; ++k)
        w.data[k] =
            k % 64 < 32 ? static_cast<std::uint8_t>(byte(rng)) : static_cast<std::uint8_t>(k);
      writer.write(w.channel_id, w.sequence, w.log_time, w.publish_time, w.data.data(),
                   w.data.size());
      written.push_back(std::move(w));
    }
    writer.close();
    return written;
  }

  fs::path dir_;
};

struct RoundTripCase {
  McapCompression compression;
  std::uint64_t chunk_size;
};

class McapRoundTrip : public McapTest, public ::testing::WithParamInterface<RoundTripCase> {};

TEST_P(McapRoundTrip, ManyChannelsThousandsOfMessagesAndBigOnes) {
  McapWriterOptions options;
  options.profile = "x-comap";
  options.library = "comap-test";
  options.compression = GetParam().compression;
  options.chunk_size = GetParam().chunk_size;
  const std::string path = file("round_trip.mcap");
  const auto written = write_log(path, options, 4000, 3000, 42, /*big_every=*/250);

  McapReader reader(path);
  EXPECT_EQ(reader.header().profile, "x-comap");
  EXPECT_EQ(reader.header().library, "comap-test");
  std::vector<McapMessage> read;
  McapMessage m;
  while (reader.next(m)) read.push_back(m);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) expect_same(written[i], read[i], i);

  ASSERT_EQ(reader.schemas().size(), 3u);
  EXPECT_EQ(reader.schemas().at(1).name, "comap::msg::Scan");
  EXPECT_EQ(reader.schemas().at(1).encoding, "omgidl");
  ASSERT_EQ(reader.channels().size(), 4u);
  EXPECT_EQ(reader.channels().at(2).topic, "comap/scan");
  EXPECT_EQ(reader.channels().at(2).schema_id, 1);
  EXPECT_EQ(reader.channels().at(2).message_encoding, "cdr");
  EXPECT_EQ(reader.channels().at(2).metadata.at("robot"), "slave2");
  EXPECT_EQ(reader.channels().at(4).metadata.size(), 2u);

  // Chunked as asked: every message in a chunk, and roughly size / chunk_size chunks.
  std::size_t chunks = 0;
  std::uint64_t last = 0;
  for (const auto& msg : read) {
    EXPECT_TRUE(msg.in_chunk);
    if (msg.record_offset != last) ++chunks, last = msg.record_offset;
  }
  std::uint64_t payload = 0;
  for (const auto& w : written) payload += w.data.size() + 31;
  EXPECT_GE(chunks, payload / (GetParam().chunk_size + 150 * 1024));
  EXPECT_LE(chunks, payload / GetParam().chunk_size + 1);
  if (GetParam().compression == McapCompression::kZstd) {
    EXPECT_LT(fs::file_size(path), payload) << "zstd should shrink the half-regular payload";
  }
}

INSTANTIATE_TEST_SUITE_P(Mcap, McapRoundTrip,
                         ::testing::Values(RoundTripCase{McapCompression::kNone, 1 << 20},
                                           RoundTripCase{McapCompression::kZstd, 1 << 20},
                                           RoundTripCase{McapCompression::kNone, 4096},
                                           RoundTripCase{McapCompression::kZstd, 4096}),
                         [](const auto& info) {
                           return std::string(info.param.compression == McapCompression::kZstd
                                                  ? "Zstd"
                                                  : "None") +
                                  "Chunk" + std::to_string(info.param.chunk_size);
                         });

TEST_F(McapTest, SummaryMatchesTheSpecLayout) {
  McapWriterOptions options;
  options.chunk_size = 2048;
  const std::string path = file("layout.mcap");
  const auto written = write_log(path, options, 300, 200, 7);
  const Bytes bytes = read_file(path);
  ASSERT_TRUE(std::equal(mcap::kMagic.begin(), mcap::kMagic.end(), bytes.end() - 8));
  const auto records = top_records(bytes);
  ASSERT_FALSE(records.empty());
  EXPECT_EQ(records.front().opcode, static_cast<std::uint8_t>(mcap::Opcode::kHeader));
  EXPECT_EQ(records.back().opcode, static_cast<std::uint8_t>(mcap::Opcode::kFooter));

  // Every Chunk is followed by its MessageIndex records; one DataEnd splits data and summary.
  std::size_t chunks = 0, chunk_indexes = 0, data_end = 0, statistics = 0, summary_offsets = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    switch (static_cast<mcap::Opcode>(records[i].opcode)) {
      case mcap::Opcode::kChunk:
        ++chunks;
        EXPECT_EQ(records[i + 1].opcode, static_cast<std::uint8_t>(mcap::Opcode::kMessageIndex));
        break;
      case mcap::Opcode::kChunkIndex:
        ++chunk_indexes;
        break;
      case mcap::Opcode::kDataEnd:
        ++data_end;
        break;
      case mcap::Opcode::kStatistics: {
        ++statistics;
        const std::uint8_t* s = &bytes[records[i].offset + mcap::kRecordPrefixSize];
        EXPECT_EQ(mcap::get_u64(s), written.size());  // message_count
        EXPECT_EQ(mcap::get_u16(s + 8), 3);           // schema_count
        EXPECT_EQ(mcap::get_u32(s + 10), 4u);         // channel_count
        EXPECT_EQ(mcap::get_u32(s + 22), chunks);     // chunk_count
        break;
      }
      case mcap::Opcode::kSummaryOffset:
        ++summary_offsets;
        break;
      default:
        break;
    }
  }
  EXPECT_GT(chunks, 3u);
  EXPECT_EQ(chunk_indexes, chunks);
  EXPECT_EQ(data_end, 1u);
  EXPECT_EQ(statistics, 1u);
  EXPECT_EQ(summary_offsets, 4u);  // Schema, Channel, Statistics, ChunkIndex groups
}

TEST_F(McapTest, EmptyLogsReadBack) {
  const std::string bare = file("bare.mcap");
  McapWriter(bare).close();
  EXPECT_TRUE(read_all(bare).empty());

  const std::string channels_only = file("channels_only.mcap");
  {
    McapWriter writer(channels_only, {});
    writer.add_channel(writer.add_schema("t::P", "omgidl", "module t { struct P { uint8 a; }; };"),
                       "t/p", "cdr");
    // No close(): the destructor finishes the file.
  }
  McapReader reader(channels_only);
  McapMessage m;
  EXPECT_FALSE(reader.next(m));
  EXPECT_EQ(reader.channels().size(), 1u);
  EXPECT_EQ(reader.schemas().size(), 1u);
}

TEST_F(McapTest, WriterRejectsMisuse) {
  McapWriter writer(file("misuse.mcap"), {});
  const std::uint8_t byte = 1;
  EXPECT_THROW(writer.write(1, 0, 0, 0, &byte, 1), std::invalid_argument);
  EXPECT_THROW(writer.add_channel(7, "t", "cdr"), std::invalid_argument);
  const auto ch = writer.add_channel(0, "schemaless", "json");
  writer.write(ch, 0, 5, 5, &byte, 1);
  writer.close();
  writer.close();  // idempotent
  EXPECT_THROW(writer.write(ch, 1, 6, 6, &byte, 1), std::logic_error);
  EXPECT_THROW(McapWriter(file("no/such/dir/x.mcap"), {}), McapError);
}

TEST_F(McapTest, WriteFailuresAreMcapErrors) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full to simulate a full disk";
  McapWriterOptions options;
  options.compression = McapCompression::kNone;
  options.chunk_size = 64 * 1024;
  const Bytes payload(100 * 1024, 0xAB);
  try {
    McapWriter writer("/dev/full", options);
    const auto ch = writer.add_channel(0, "t", "x-raw");
    for (int i = 0; i < 100; ++i) writer.write(ch, i, i, i, payload.data(), payload.size());
    writer.close();
    ADD_FAILURE() << "writing 10 MB to /dev/full succeeded";
  } catch (const McapError& e) {
    EXPECT_EQ(e.path(), "/dev/full");
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
}

// Cutting the file anywhere must never look like a clean end: the reader yields a prefix of the
// messages (every whole chunk before the cut) and then throws an error naming path and offset.
class McapTruncation : public McapTest, public ::testing::WithParamInterface<McapCompression> {};

TEST_P(McapTruncation, EveryCutYieldsAPrefixThenThrows) {
  McapWriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 1024;
  const std::string full = file("full.mcap");
  const auto written = write_log(full, options, 200, 120, 99);
  const Bytes bytes = read_file(full);
  ASSERT_EQ(read_all(full).size(), written.size());
  const auto records = top_records(bytes);
  std::size_t data_end_offset = 0;
  for (const auto& r : records)
    if (r.opcode == static_cast<std::uint8_t>(mcap::Opcode::kDataEnd)) data_end_offset = r.offset;
  ASSERT_GT(data_end_offset, 0u);

  std::vector<std::size_t> cuts;
  for (std::size_t cut = 0; cut < bytes.size(); cut += 13) cuts.push_back(cut);
  for (std::size_t cut = bytes.size() > 400 ? bytes.size() - 400 : 0; cut < bytes.size(); ++cut)
    cuts.push_back(cut);
  for (const auto& r : records)  // at and around every record boundary
    for (std::size_t d : {0, 1, 8, 9, 10})
      if (r.offset + d < bytes.size()) cuts.push_back(r.offset + d);

  for (const std::size_t cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(bytes.size()));
    // A fresh name per cut: rewriting one truncated file makes ext4 flush it on every close.
    const std::string path = file("cut" + std::to_string(cut) + ".mcap");
    write_file(path, Bytes(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)));
    std::vector<McapMessage> got;
    bool threw = false;
    try {
      McapReader reader(path);
      McapMessage m;
      while (true) {
        bool more = false;
        try {
          more = reader.next(m);
        } catch (const McapError& e) {
          threw = true;
          EXPECT_EQ(e.path(), path);
          EXPECT_LE(e.offset(), cut);
          EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("at offset " + std::to_string(e.offset())),
                    std::string::npos)
              << e.what();
          EXPECT_THROW(reader.next(m), McapError) << "the error must stick";
          break;
        }
        ASSERT_TRUE(more) << "a truncated file ended cleanly after " << got.size() << " messages";
        got.push_back(m);
      }
    } catch (const McapError& e) {
      threw = true;  // the magic or the Header was cut
      EXPECT_EQ(e.path(), path);
      EXPECT_LT(cut, 8u + 9 + 4 + 4 + 5)
          << "only a cut magic or Header fails the constructor: " << e.what();
    }
    EXPECT_TRUE(threw);
    ASSERT_LE(got.size(), written.size());
    for (std::size_t i = 0; i < got.size(); ++i) expect_same(written[i], got[i], i);
    // Every chunk lies before DataEnd: past it, all messages were read before the error.
    if (cut > data_end_offset) {
      EXPECT_EQ(got.size(), written.size());
    }
    fs::remove(path);
  }
}

INSTANTIATE_TEST_SUITE_P(Mcap, McapTruncation,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd),
                         [](const auto& info) {
                           return info.param == McapCompression::kZstd ? "Zstd" : "None";
                         });

class McapCorruption : public McapTest, public ::testing::WithParamInterface<McapCompression> {};

TEST_P(McapCorruption, BitflipInAChunkIsACrcError) {
  McapWriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 4096;
  const std::string path = file("flip.mcap");
  write_log(path, options, 400, 300, 5);
  Bytes bytes = read_file(path);
  std::size_t flipped_chunk = 0;
  for (const auto& r : top_records(bytes)) {
    if (r.opcode != static_cast<std::uint8_t>(mcap::Opcode::kChunk)) continue;
    if (++flipped_chunk < 2) continue;  // the second chunk: the first reads back fine
    // Flip a bit late in the records: message payload, past the zstd frame header.
    bytes[r.offset + mcap::kRecordPrefixSize + r.length - 40] ^= 0x10;
    flipped_chunk = r.offset;
    break;
  }
  write_file(path, bytes);
  std::string error;
  const auto got = read_until_error(path, &error);
  EXPECT_FALSE(got.empty()) << "the first chunk is intact";
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("at offset " + std::to_string(flipped_chunk)), std::string::npos) << error;
  if (GetParam() == McapCompression::kNone) {
    EXPECT_NE(error.find("Chunk CRC mismatch"), std::string::npos) << error;
  } else {  // zstd carries no checksum of its own: a flipped literal decodes to wrong bytes
    EXPECT_TRUE(error.find("Chunk CRC mismatch") != std::string::npos ||
                error.find("corrupt zstd") != std::string::npos)
        << error;
  }
}

TEST_P(McapCorruption, AnySingleBitflipIsCaught) {
  // Chunk, data section and summary CRCs and the MessageIndex check together cover every byte.
  McapWriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 512;
  const std::string path = file("clean.mcap");
  write_log(path, options, 60, 80, 11);
  const Bytes clean = read_file(path);
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 400; ++trial) {
    Bytes bytes = clean;
    const std::size_t at = rng() % bytes.size();
    bytes[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    const std::string flipped = file("flipped" + std::to_string(trial) + ".mcap");
    write_file(flipped, bytes);
    std::string error;
    read_until_error(flipped, &error);
    EXPECT_FALSE(error.empty()) << "a flipped bit at offset " << at << " went unnoticed";
    fs::remove(flipped);
  }
}

INSTANTIATE_TEST_SUITE_P(Mcap, McapCorruption,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd),
                         [](const auto& info) {
                           return info.param == McapCompression::kZstd ? "Zstd" : "None";
                         });

TEST_F(McapTest, DataSectionCrcCatchesCorruptionOutsideChunks) {
  const std::string path = file("topic.mcap");
  write_log(path, {}, 10, 10, 3);
  Bytes bytes = read_file(path);
  for (const auto& r : top_records(bytes))
    if (r.opcode == static_cast<std::uint8_t>(mcap::Opcode::kChannel)) {
      bytes[r.offset + mcap::kRecordPrefixSize + 2 + 2 + 4] ^= 0x01;  // first topic byte
      break;
    }
  write_file(path, bytes);
  std::string error;
  EXPECT_EQ(read_until_error(path, &error).size(), 10u);
  EXPECT_NE(error.find("data section CRC mismatch"), std::string::npos) << error;
}

TEST_F(McapTest, BadMagicAndEmptyFile) {
  const std::string empty = file("empty.mcap");
  write_file(empty, {});
  try {
    McapReader reader(empty);
    ADD_FAILURE() << "an empty file opened";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find(empty + ": empty file at offset 0"), std::string::npos)
        << e.what();
  }

  const std::string text = file("text.mcap");
  const std::string hello = "hello, this is not an MCAP file at all";
  write_file(text, Bytes(hello.begin(), hello.end()));
  try {
    McapReader reader(text);
    ADD_FAILURE() << "a text file opened";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find(text + ": bad magic at offset 0"), std::string::npos)
        << e.what();
  }

  const std::string tiny = file("tiny.mcap");
  write_file(tiny, Bytes(mcap::kMagic.begin(), mcap::kMagic.begin() + 5));
  EXPECT_THROW(McapReader{tiny}, McapError);

  // A good file whose trailing magic is damaged reads all messages, then fails.
  const std::string tail = file("tail.mcap");
  write_log(tail, {}, 20, 50, 8);
  Bytes bytes = read_file(tail);
  bytes.back() = 'X';
  write_file(tail, bytes);
  std::string error;
  EXPECT_EQ(read_until_error(tail, &error).size(), 20u);
  EXPECT_NE(error.find("bad trailing magic at offset " + std::to_string(bytes.size() - 8)),
            std::string::npos)
      << error;

  EXPECT_THROW(McapReader{file("missing.mcap")}, McapError);
}

// Hand-built files for what our writer never produces: unchunked messages, unknown opcodes,
// zero CRCs, no summary, foreign compression.
struct HandBuilt {
  Bytes bytes{mcap::kMagic.begin(), mcap::kMagic.end()};
  void record(std::uint8_t opcode, const Bytes& content) {
    mcap::put_u8(bytes, opcode);
    mcap::put_u64(bytes, content.size());
    bytes.insert(bytes.end(), content.begin(), content.end());
  }
  void record(mcap::Opcode opcode, const Bytes& content) {
    record(static_cast<std::uint8_t>(opcode), content);
  }
  static Bytes message(std::uint16_t channel, std::uint32_t seq, std::uint64_t t,
                       const std::string& d) {
    Bytes c;
    mcap::put_u16(c, channel);
    mcap::put_u32(c, seq);
    mcap::put_u64(c, t);
    mcap::put_u64(c, t);
    c.insert(c.end(), d.begin(), d.end());
    return c;
  }
  static Bytes chunk(const Bytes& records, const std::string& compression, std::uint64_t t0,
                     std::uint64_t t1) {
    Bytes c;
    mcap::put_u64(c, t0);
    mcap::put_u64(c, t1);
    mcap::put_u64(c, records.size());
    mcap::put_u32(c, 0);  // no CRC
    mcap::put_string(c, compression);
    mcap::put_u64(c, records.size());
    c.insert(c.end(), records.begin(), records.end());
    return c;
  }
  void finish() {
    record(mcap::Opcode::kDataEnd, Bytes(4, 0));
    record(mcap::Opcode::kFooter, Bytes(20, 0));  // no summary, no CRC
    bytes.insert(bytes.end(), mcap::kMagic.begin(), mcap::kMagic.end());
  }
};

HandBuilt header_and_channel() {
  HandBuilt f;
  Bytes header;
  mcap::put_string(header, "");
  mcap::put_string(header, "hand");
  f.record(mcap::Opcode::kHeader, header);
  Bytes channel;
  mcap::put_u16(channel, 3);
  mcap::put_u16(channel, 0);
  mcap::put_string(channel, "raw");
  mcap::put_string(channel, "x-bytes");
  mcap::put_string_map(channel, {});
  f.record(mcap::Opcode::kChannel, channel);
  return f;
}

TEST_F(McapTest, ReadsUnchunkedMessagesAndSkipsUnknownRecords) {
  HandBuilt f = header_and_channel();
  f.record(0x80, Bytes{1, 2, 3});  // an application extension record
  f.record(mcap::Opcode::kMessage, HandBuilt::message(3, 1, 100, "one"));
  Bytes records;
  mcap::put_record(records, mcap::Opcode::kMessage, HandBuilt::message(3, 2, 200, "two"));
  mcap::put_u8(records, 0x81);  // unknown record inside a chunk
  mcap::put_u64(records, 2);
  mcap::put_u16(records, 0xBEEF);
  mcap::put_record(records, mcap::Opcode::kMessage, HandBuilt::message(3, 3, 300, ""));
  f.record(mcap::Opcode::kChunk, HandBuilt::chunk(records, "", 200, 300));
  f.record(mcap::Opcode::kMetadata, Bytes(12, 0));
  f.finish();
  const std::string path = file("hand.mcap");
  write_file(path, f.bytes);

  const auto got = read_all(path);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_FALSE(got[0].in_chunk);
  EXPECT_EQ(std::string(got[0].data.begin(), got[0].data.end()), "one");
  EXPECT_TRUE(got[1].in_chunk);
  EXPECT_EQ(std::string(got[1].data.begin(), got[1].data.end()), "two");
  EXPECT_EQ(got[2].sequence, 3u);
  EXPECT_TRUE(got[2].data.empty());
  EXPECT_EQ(got[1].record_offset, got[2].record_offset);
}

TEST_F(McapTest, RejectsForeignCompressionAndUndefinedChannels) {
  {
    HandBuilt f = header_and_channel();
    Bytes records;
    mcap::put_record(records, mcap::Opcode::kMessage, HandBuilt::message(3, 1, 1, "x"));
    f.record(mcap::Opcode::kChunk, HandBuilt::chunk(records, "lz4", 1, 1));
    f.finish();
    const std::string path = file("lz4.mcap");
    write_file(path, f.bytes);
    std::string error;
    read_until_error(path, &error);
    EXPECT_NE(error.find("unsupported Chunk compression"), std::string::npos) << error;
    EXPECT_NE(error.find("'lz4'"), std::string::npos) << error;
  }
  {
    HandBuilt f = header_and_channel();
    f.record(mcap::Opcode::kMessage, HandBuilt::message(9, 1, 1, "x"));
    f.finish();
    const std::string path = file("undefined_channel.mcap");
    write_file(path, f.bytes);
    std::string error;
    read_until_error(path, &error);
    EXPECT_NE(error.find("undefined channel"), std::string::npos) << error;
  }
  {
    // A record whose length runs far past the end of the file.
    HandBuilt f = header_and_channel();
    mcap::put_u8(f.bytes, static_cast<std::uint8_t>(mcap::Opcode::kChunk));
    mcap::put_u64(f.bytes, 1ull << 60);
    f.bytes.resize(f.bytes.size() + 50);
    const std::string path = file("huge_length.mcap");
    write_file(path, f.bytes);
    std::string error;
    read_until_error(path, &error);
    EXPECT_NE(error.find("truncated record at offset"), std::string::npos) << error;
    EXPECT_NE(error.find("needs 1152921504606846976 bytes, 50 left"), std::string::npos) << error;
  }
}

}  // namespace mcap_test
}  // namespace comap::log
