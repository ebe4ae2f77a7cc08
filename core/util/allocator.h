// SPDX-License-Identifier: MIT
//
// Process-wide allocator tuning for programs that render frame after frame.
#pragma once

#include <cstddef>

namespace irt {

/// Keeps freed large blocks in the heap instead of handing them back to the system: each
/// frame allocates its image and per-pixel arrays (tens of MB at 1200x900) and frees the
/// last ones, and with glibc's defaults every such block is a fresh mmap, or the heap is
/// trimmed past it, and its pages all fault in again (measured, irt replay at 1200x900: a
/// frame that reuses its pixels took 180–400 ms with the defaults, 38–78 ms with this).
/// Call once at the start of main; a no-op elsewhere than glibc.
void keepFreedFrameMemory();

/// The size of a transparent huge page (2 MiB on x86-64 and most arm64 kernels).
inline constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;

/// Asks the kernel to back [p, p + bytes) with transparent huge pages where it can (Linux
/// madvise(MADV_HUGEPAGE) on the whole 2 MiB pages inside the range; a no-op elsewhere, and
/// when the kernel has them turned off). A block's first writes then fault in one page per
/// 2 MiB instead of one per 4 KiB. On these virtual machines a fault costs 10–15 µs: 48 MB
/// of fresh frame arrays took 128 ms to touch with small pages, 3–24 ms with huge ones.
/// The memory is the same; only how it is mapped changes.
void adviseHugePages(void* p, std::size_t bytes) noexcept;

}  // namespace irt
