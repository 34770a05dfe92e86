// Interop: a file from McapWriter must open in the reference TypeScript stack (@mcap/core's
// indexed reader, omgidl + CDR decoding), run through tests/tools/mcap-check/check.mjs.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "log/mcap_reader.h"
#include "log/mcap_records.h"
#include "log/mcap_writer.h"

namespace comap::log {
namespace mcap_node_check_test {

namespace fs = std::filesystem;

constexpr const char* kSchema =
    "module t {\n"
    "  struct P {\n"
    "    uint32 a;\n"
    "    sequence<uint16> b;\n"
    "    double c;\n"
    "  };\n"
    "};\n";

// Plain CDR (XCDR1) little-endian, by hand: the 4-byte encapsulation header 00 01 00 00 (CDR_LE),
// then each field aligned to its own size counted from the end of that header.
std::vector<std::uint8_t> encode_p(std::uint32_t a, const std::vector<std::uint16_t>& b, double c) {
  std::vector<std::uint8_t> out = {0x00, 0x01, 0x00, 0x00};
  auto align = [&](std::size_t n) {
    while ((out.size() - 4) % n != 0) out.push_back(0);
  };
  mcap::put_u32(out, a);
  mcap::put_u32(out, static_cast<std::uint32_t>(b.size()));
  for (std::uint16_t v : b) mcap::put_u16(out, v);
  align(8);
  std::uint64_t bits;
  static_assert(sizeof bits == sizeof c);
  std::memcpy(&bits, &c, sizeof bits);
  mcap::put_u64(out, bits);
  return out;
}

struct CommandResult {
  int status = -1;
  std::string output;
};

CommandResult run_command(const std::string& command) {
  CommandResult r;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class McapNodeCheck : public ::testing::TestWithParam<McapCompression> {
 protected:
  void SetUp() override {
    tool_ = fs::path(COMAP_SOURCE_ROOT) / "tests/tools/mcap-check";
    if (run_command("node --version >/dev/null 2>&1").status != 0)
      GTEST_SKIP() << "node is not on PATH; install Node.js >= 18 to run the MCAP interop check";
    if (!fs::is_directory(tool_ / "node_modules"))
      GTEST_SKIP() << "no " << (tool_ / "node_modules").string()
                   << "; run `npm ci` in tests/tools/mcap-check to run the MCAP interop check";
    std::string tmpl = (fs::path(::testing::TempDir()) / "comap_mcap_node_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  CommandResult check(const fs::path& file) const {
    return run_command("node '" + (tool_ / "check.mjs").string() + "' '" + file.string() +
                       "' 2>&1");
  }

  fs::path tool_;
  fs::path dir_;
};

TEST_P(McapNodeCheck, ReferenceReaderDecodesEveryMessage) {
  const fs::path file = dir_ / "p.mcap";
  constexpr int kMessages = 700;
  {
    McapWriterOptions options;
    options.compression = GetParam();
    options.chunk_size = 4096;  // many chunks, so the ChunkIndex and MessageIndex records matter
    McapWriter writer(file.string(), options);
    const auto schema = writer.add_schema("t::P", kSchemaEncodingOmgIdl, kSchema);
    const auto p1 = writer.add_channel(schema, "t/p1", kMessageEncodingCdr, {{"robot", "r1"}});
    const auto p2 = writer.add_channel(schema, "t/p2", kMessageEncodingCdr);
    for (int i = 0; i < kMessages; ++i) {
      std::vector<std::uint16_t> b(static_cast<std::size_t>(i % 37));
      for (std::size_t k = 0; k < b.size(); ++k) b[k] = static_cast<std::uint16_t>(i * 31 + k);
      const auto bytes = encode_p(static_cast<std::uint32_t>(i) * 1000u + 7u, b, 0.5 * i);
      const std::uint64_t t = 1'000'000'000ull + static_cast<std::uint64_t>(i) * 1'000'000ull;
      writer.write(i % 3 == 0 ? p2 : p1, static_cast<std::uint32_t>(i), t, t, bytes.data(),
                   bytes.size());
    }
    writer.close();
  }

  const CommandResult r = check(file);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output);
  EXPECT_EQ(json["messages"], kMessages);
  EXPECT_EQ(json["decoded_ok"], kMessages);
  EXPECT_TRUE(json["errors"].empty()) << r.output;
  ASSERT_EQ(json["channels"].size(), 2u);
  const auto& p1 = json["channels"][0];
  const auto& p2 = json["channels"][1];
  EXPECT_EQ(p1["topic"], "t/p1");
  EXPECT_EQ(p1["schema"], "t::P");
  EXPECT_EQ(p1["message_encoding"], "cdr");
  EXPECT_EQ(p1["count"], kMessages - (kMessages + 2) / 3);
  EXPECT_EQ(p2["count"], (kMessages + 2) / 3);
  // Message 1 is the first on t/p1: a = 1007, b = [31], c = 0.5.
  EXPECT_EQ(p1["first"]["a"], 1007);
  EXPECT_EQ(p1["first"]["b"], nlohmann::json::array({31}));
  EXPECT_DOUBLE_EQ(p1["first"]["c"].get<double>(), 0.5);
  // Message 0 is the first on t/p2: a = 7, b = [], c = 0.
  EXPECT_EQ(p2["first"]["a"], 7);
  EXPECT_TRUE(p2["first"]["b"].empty());
}

TEST_P(McapNodeCheck, ReferenceReaderRejectsACorruptChunk) {
  // Guards the guard: check.mjs must fail when the file is bad, or the test above proves nothing.
  const fs::path file = dir_ / "bad.mcap";
  {
    McapWriterOptions options;
    options.compression = GetParam();
    McapWriter writer(file.string(), options);
    const auto ch = writer.add_channel(writer.add_schema("t::P", kSchemaEncodingOmgIdl, kSchema),
                                       "t/p", kMessageEncodingCdr);
    for (int i = 0; i < 50; ++i) {
      const auto bytes = encode_p(static_cast<std::uint32_t>(i), {1, 2, 3}, 1.0);
      writer.write(ch, static_cast<std::uint32_t>(i), 10 + i, 10 + i, bytes.data(), bytes.size());
    }
  }
  std::vector<std::uint8_t> bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // The one chunk follows Header, Schema and Channel; flip a byte well inside its records.
  std::size_t at = mcap::kMagic.size();
  while (bytes[at] != static_cast<std::uint8_t>(mcap::Opcode::kChunk))
    at += mcap::kRecordPrefixSize + mcap::get_u64(&bytes[at + 1]);
  const std::uint64_t length = mcap::get_u64(&bytes[at + 1]);
  bytes[at + mcap::kRecordPrefixSize + length - 20] ^= 0x40;
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  }
  const CommandResult r = check(file);
  EXPECT_NE(r.status, 0) << r.output;
}

TEST_P(McapNodeCheck, OurReaderReadsTheReferenceWriter) {
  // The other direction: a file from @mcap/core's McapWriter (tests/tools/mcap-check/write.mjs)
  // with its CRCs, indexes, attachment and metadata must read back message for message. The
  // reference writer has no zstd, so the parameter picks chunked (zstd) or unchunked (none).
  const bool chunked = GetParam() == McapCompression::kZstd;
  const fs::path file = dir_ / "reference.mcap";
  const CommandResult w =
      run_command("node '" + (tool_ / "write.mjs").string() + "' '" + file.string() + "'" +
                  (chunked ? "" : " --unchunked") + " --count 300 2>&1");
  ASSERT_EQ(w.status, 0) << w.output;

  McapReader reader(file.string());
  EXPECT_EQ(reader.header().profile, "x-reference");
  McapMessage m;
  int i = 0;
  while (reader.next(m)) {
    SCOPED_TRACE("message " + std::to_string(i));
    ASSERT_EQ(m.sequence, static_cast<std::uint32_t>(i));
    ASSERT_EQ(m.log_time_ns, 1000u + 10u * i);
    ASSERT_EQ(m.publish_time_ns, 999u + 10u * i);
    ASSERT_EQ(m.in_chunk, chunked);
    const McapChannel& channel = reader.channels().at(m.channel_id);
    EXPECT_EQ(channel.topic, i % 2 == 0 ? "t/a" : "t/b");
    ASSERT_EQ(m.data.size(), static_cast<std::size_t>(i % 50));
    for (std::size_t k = 0; k < m.data.size(); ++k)
      ASSERT_EQ(m.data[k], static_cast<std::uint8_t>(i * 7 + k));
    ++i;
  }
  EXPECT_EQ(i, 300);
  ASSERT_EQ(reader.schemas().size(), 1u);
  EXPECT_EQ(reader.schemas().begin()->second.name, "t::P");
  EXPECT_EQ(reader.channels().size(), 2u);
}

INSTANTIATE_TEST_SUITE_P(Mcap, McapNodeCheck,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd),
                         [](const auto& info) {
                           return info.param == McapCompression::kZstd ? "Zstd" : "None";
                         });

}  // namespace mcap_node_check_test
}  // namespace comap::log
