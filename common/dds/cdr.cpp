#include "dds/cdr.h"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstring>
#include <string>

namespace comap::dds {

namespace {
constexpr std::uint32_t kXcdr1 = 1;  // CDR_ENC_VERSION_1
// RTPS encapsulation identifier CDR_LE: bytes 00 01, then two option bytes.
constexpr std::uint8_t kHeaderLe[4] = {0x00, 0x01, 0x00, 0x00};
constexpr std::uint8_t kHeaderBe[4] = {0x00, 0x00, 0x00, 0x00};
}  // namespace

std::vector<std::uint8_t> encode_cdr(const void* sample, const dds_topic_descriptor_t* desc) {
  dds_ostreamLE_t os;
  dds_ostreamLE_init(&os, 0, kXcdr1);
  if (!dds_stream_writeLE(&os, static_cast<const char*>(sample), desc->m_ops)) {
    // Cyclone releases the stream's buffer itself on this path (finishing it here would free
    // it twice), so the stream is abandoned as it is.
    throw CdrError(std::string("cannot serialize ") + desc->m_typename +
                   ": a sequence or string exceeds its IDL bound");
  }
  std::vector<std::uint8_t> bytes(4 + os.x.m_index);
  std::memcpy(bytes.data(), kHeaderLe, 4);
  if (os.x.m_index) std::memcpy(bytes.data() + 4, os.x.m_buffer, os.x.m_index);
  dds_ostreamLE_fini(&os);
  return bytes;
}

void SampleDeleter::operator()(void* sample) const {
  if (!sample) return;
  dds_stream_free_sample(sample, desc->m_ops);
  dds_free(sample);
}

SamplePtr decode_cdr(const std::uint8_t* data, std::size_t size,
                     const dds_topic_descriptor_t* desc) {
  if (size < 4) throw CdrError("CDR buffer of " + std::to_string(size) + " bytes has no header");
  bool swap = false;
  if (std::memcmp(data, kHeaderLe, 2) == 0) {
    swap = false;
  } else if (std::memcmp(data, kHeaderBe, 2) == 0) {
    swap = true;  // big-endian data on this little-endian host
  } else {
    throw CdrError("unsupported CDR encapsulation " + std::to_string(data[0]) + "," +
                   std::to_string(data[1]) + " (expected plain CDR)");
  }
  if (size - 4 > UINT32_MAX) throw CdrError("CDR buffer too large");
  // Nothing after the header is no sample of any type (and an empty body has no data pointer
  // to hand to the normalizer).
  if (size == 4) throw CdrError("CDR buffer of 4 bytes holds only the header");
  // Normalization validates every length against the buffer and the IDL bounds and swaps
  // byte order in place, so it needs a private copy.
  std::vector<char> body(data + 4, data + size);
  std::uint32_t offset = 0;
  if (!dds_stream_normalize_data(body.data(), &offset, static_cast<std::uint32_t>(body.size()),
                                 swap, kXcdr1, desc->m_ops))
    throw CdrError(std::string("malformed CDR for ") + desc->m_typename + " (" +
                   std::to_string(size) + " bytes)");
  void* sample = dds_alloc(desc->m_size);
  std::memset(sample, 0, desc->m_size);
  dds_istream_t is;
  dds_istream_init(&is, static_cast<std::uint32_t>(body.size()), body.data(), kXcdr1);
  dds_stream_read(&is, static_cast<char*>(sample), desc->m_ops);
  dds_istream_fini(&is);
  return SamplePtr(sample, SampleDeleter{desc});
}

}  // namespace comap::dds
