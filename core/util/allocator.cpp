// SPDX-License-Identifier: MIT
#include "util/allocator.h"

#include <cstdlib>  // defines __GLIBC__ (through <features.h>) before the test below
#if defined(__GLIBC__)
#include <malloc.h>
#endif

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

}  // namespace irt
