#pragma once
// Process set-up for moving ~150 KB scans. glibc serves blocks above 128 KiB with mmap and
// returns them with munmap, so every received or written scan buffer would be fresh pages:
// about 37 page faults per scan, which on a VM caps throughput at a few thousand scans/s.
// Raising the mmap and trim thresholds keeps those buffers in the heap and reuses them.
namespace comap::dds {

void tune_allocator_for_large_samples();

}  // namespace comap::dds
