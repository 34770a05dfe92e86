#pragma once
// XCDR1 little-endian bytes of an IDL sample, with the 4-byte encapsulation header, exactly
// what goes on the wire and into MCAP logs ("cdr" message encoding). Uses Cyclone's own
// serializer driven by the idlc-generated op codes.
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

namespace comap::dds {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::vector<std::uint8_t> encode_cdr(const void* sample, const dds_topic_descriptor_t* desc);

// Validates the bytes (header, lengths, sequence bounds) before deserializing into a sample
// allocated by Cyclone's allocator; throws CdrError naming what is wrong.
struct SampleDeleter {
  const dds_topic_descriptor_t* desc;
  void operator()(void* sample) const;
};
using SamplePtr = std::unique_ptr<void, SampleDeleter>;
SamplePtr decode_cdr(const std::uint8_t* data, std::size_t size,
                     const dds_topic_descriptor_t* desc);

template <typename T>
std::unique_ptr<T, SampleDeleter> decode_cdr_as(const std::vector<std::uint8_t>& bytes,
                                                const dds_topic_descriptor_t* desc) {
  SamplePtr p = decode_cdr(bytes.data(), bytes.size(), desc);
  return std::unique_ptr<T, SampleDeleter>(static_cast<T*>(p.release()), p.get_deleter());
}

}  // namespace comap::dds
