// SPDX-License-Identifier: MIT
#include "util/allocator.h"

#include <cstdlib>  // defines __GLIBC__ (through <features.h>) before the test below
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <cstdint>

namespace irt {

void keepFreedFrameMemory() {
#if defined(__GLIBC__)
    // Blocks up to 32 MiB (glibc's largest threshold on 64 bits; a 1200x900 frame's
    // per-pixel array is 26 MB) come from the heap, and the heap is trimmed only past
    // 1 GiB free. A larger threshold is accepted but, measured, does not keep the blocks.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

void adviseHugePages(void* p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const auto begin = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t first = (begin + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
    const std::uintptr_t last = (begin + bytes) & ~(kHugePageBytes - 1);
    if (last > first)  // a failure (no THP in this kernel) leaves small pages: nothing to do
        (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

}  // namespace irt
