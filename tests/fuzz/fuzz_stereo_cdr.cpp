// A stereo frame's bytes as the master receives them on comap/stereo (or reads them from a
// --stereo-log): Cyclone's normalize + read (dds::decode_cdr, as on the live domain), then
// dds::from_wire, which refuses a frame it cannot use with std::invalid_argument.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "dds/cdr.h"
#include "dds/stereo_convert.h"
#include "stereo.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace comap;
  dds::SamplePtr sample;
  try {
    sample = dds::decode_cdr(data, size, &comap_msg_StereoFrame_desc);
  } catch (const dds::CdrError&) {
    return 0;
  }
  const auto& msg = *static_cast<const comap_msg_StereoFrame*>(sample.get());
  try {
    const camera::StereoFrame frame = dds::from_wire(msg);
    if (frame.left.total() != static_cast<std::size_t>(msg.left.width) * msg.left.height ||
        frame.right.size() != frame.left.size()) {
      std::fprintf(stderr, "fuzz_stereo_cdr: accepted images of the wrong size\n");
      std::abort();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
