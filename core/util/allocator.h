// SPDX-License-Identifier: MIT
//
// Process-wide allocator tuning for programs that render frame after frame.
#pragma once

namespace irt {

/// Keeps freed large blocks in the heap instead of handing them back to the system: each
/// frame allocates its image and per-pixel arrays (tens of MB at 1200x900) and frees the
/// last ones, and with glibc's defaults every such block is a fresh mmap whose pages all
/// fault in again (measured: a frame that reuses its pixels took 140–190 ms instead of
/// 35–40 ms on these virtual machines). Call once at the start of main; a no-op elsewhere than glibc.
void keepFreedFrameMemory();

}  // namespace irt
