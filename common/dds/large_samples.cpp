#include "dds/large_samples.h"

#include <malloc.h>

namespace comap::dds {

void tune_allocator_for_large_samples() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace comap::dds
