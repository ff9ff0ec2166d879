#pragma once
/// @file
/// Process-wide heap settings for programs that process scan after scan (the fednav CLI,
/// bench_keypoints). Call once at start; the library itself never changes them.

#include <cstddef>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace fednav {

/// Keeps freed heap memory mapped instead of handing it back to the system. Keypoint detection
/// and registration allocate and free a few megabytes per scan; with glibc's defaults those pages
/// are unmapped after each scan and faulted in (and zeroed) again on the next: Voxel-SIFT on a
/// 24k-point scan then takes 14–21 ms per call in a loop instead of 7.5 ms, and a registration
/// 51 ms instead of 41 ms. Allocations below `mmap_threshold` come from the heap, which keeps `top_pad`
/// bytes beyond what is in use. No effect outside glibc.
inline void keep_freed_heap_mapped(std::size_t mmap_threshold = std::size_t{32} << 20,
                                   std::size_t top_pad = std::size_t{64} << 20) {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(mmap_threshold));
  mallopt(M_TOP_PAD, static_cast<int>(top_pad));
#else
  (void)mmap_threshold;
  (void)top_pad;
#endif
}

}  // namespace fednav
