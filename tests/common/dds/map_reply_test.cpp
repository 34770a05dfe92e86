#include "dds/map_reply.h"

#include <gtest/gtest.h>

#include "dds/cdr.h"

namespace comap::dds {
namespace map_reply_test {

// Chunks written, as a client reads them: each sample through CDR, in the given order.
std::vector<std::vector<std::uint8_t>> chunks_of(const MapAnswer& answer) {
  std::vector<std::vector<std::uint8_t>> out;
  write_reply_chunks("client-1", "req-1", answer, [&](const comap_msg_MapReply& r) {
    out.push_back(encode_cdr(&r, &comap_msg_MapReply_desc));
  });
  return out;
}

MapAnswer mesh_of(std::size_t vertices, std::size_t triangles) {
  MapAnswer a;
  a.json = "{\"n\": 1}";
  for (std::size_t i = 0; i < vertices; ++i) {
    a.geometry.vertices.emplace_back(float(i), 0.5f, -float(i));
    a.geometry.colours.push_back({std::uint8_t(i), 1, 2});
  }
  for (std::size_t i = 0; i < triangles; ++i)
    a.geometry.triangles.push_back({std::uint32_t(i % vertices), std::uint32_t((i + 1) % vertices),
                                    std::uint32_t((i + 2) % vertices)});
  return a;
}

TEST(MapReply, ALargeMeshTravelsInChunksAndIsAssembledInAnyOrder) {
  const MapAnswer sent =
      mesh_of(comap_msg_MAX_REPLY_POINTS * 2 + 10, comap_msg_MAX_REPLY_TRIANGLES + 5);
  auto chunks = chunks_of(sent);
  ASSERT_EQ(chunks.size(), 3u);
  std::swap(chunks[0], chunks[2]);  // delivery order is not chunk order
  ReplyAssembler assembler("client-1", "req-1");
  for (const auto& bytes : chunks) {
    EXPECT_FALSE(assembler.complete());
    auto msg = decode_cdr_as<comap_msg_MapReply>(bytes, &comap_msg_MapReply_desc);
    EXPECT_TRUE(assembler.add(*msg));
  }
  ASSERT_TRUE(assembler.complete());
  const MapAnswer got = assembler.take();
  EXPECT_TRUE(got.ok);
  EXPECT_EQ(got.json, sent.json);
  EXPECT_EQ(got.geometry.vertices, sent.geometry.vertices);
  EXPECT_EQ(got.geometry.colours, sent.geometry.colours);
  EXPECT_EQ(got.geometry.triangles, sent.geometry.triangles);
}

TEST(MapReply, AnotherClientsOrRequestsChunksAreIgnored) {
  const auto chunks = chunks_of(mesh_of(10, 3));
  auto msg = decode_cdr_as<comap_msg_MapReply>(chunks[0], &comap_msg_MapReply_desc);
  ReplyAssembler other_client("client-2", "req-1"), other_request("client-1", "req-2");
  EXPECT_FALSE(other_client.add(*msg));
  EXPECT_FALSE(other_request.add(*msg));
  EXPECT_FALSE(other_client.complete());
}

TEST(MapReply, AnErrorIsOneChunkAndChunksThatDisagreeAreRefused) {
  const MapAnswer error = MapAnswer::error("bad \xff request");
  const auto chunks = chunks_of(error);
  ASSERT_EQ(chunks.size(), 1u);
  ReplyAssembler assembler("client-1", "req-1");
  assembler.add(*decode_cdr_as<comap_msg_MapReply>(chunks[0], &comap_msg_MapReply_desc));
  const MapAnswer got = assembler.take();
  EXPECT_FALSE(got.ok);
  EXPECT_NE(got.json.find("bad"), std::string::npos) << got.json;

  comap_msg_MapReply a{}, b{};
  std::snprintf(a.client_id, sizeof a.client_id, "c");
  std::snprintf(a.request_id, sizeof a.request_id, "r");
  b = a;
  a.chunk_count = 2;
  b.chunk_count = 3;
  b.chunk_index = 1;
  ReplyAssembler mixed("c", "r");
  mixed.add(a);
  mixed.add(b);
  EXPECT_FALSE(mixed.complete());
  EXPECT_THROW(mixed.take(), std::runtime_error);
}

}  // namespace map_reply_test
}  // namespace comap::dds
