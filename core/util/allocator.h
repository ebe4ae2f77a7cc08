// SPDX-License-Identifier: MIT
//
// Process-wide allocator tuning for programs that render frame after frame.
#pragma once

namespace irt {

/// Keeps freed large blocks in the heap instead of handing them back to the system: each
/// frame allocates its image and per-pixel arrays (tens of MB at 1200x900) and frees the
/// last ones, and with glibc's defaults every such block is a fresh mmap, or the heap is
/// trimmed past it, and its pages all fault in again (measured, irt replay at 1200x900: a
/// frame that reuses its pixels took 180–400 ms with the defaults, 38–78 ms with this).
/// Call once at the start of main; a no-op elsewhere than glibc.
void keepFreedFrameMemory();

}  // namespace irt
