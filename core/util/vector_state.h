// SPDX-License-Identifier: MIT
//
// The upper halves of the AVX registers, which code that leaves them in use makes every SSE
// instruction after it pay for. irt is built for baseline x86-64, so its floating point is
// SSE throughout. On a core whose AVX upper state is "dirty" (set by 256-bit code that did
// not end with vzeroupper), each SSE instruction waits on a merge with it. A new thread
// starts with the registers of the thread that made it, and constructing a QApplication
// leaves the GUI thread's upper state dirty (measured with xgetbv(1) on Qt 6.4 and Debian
// 12's Mesa), so every thread the studio started inherited it. There, decoding a
// 4096 × 4096 texture took 8.7 s against 1.25 s in `irt` (1.66 s with the state cleared).
#pragma once

namespace irt {

/// Clears the upper halves of the AVX registers on this thread (vzeroupper), where the CPU
/// has AVX; a no-op elsewhere. Cheap (one instruction): call it where a thread starts
/// heavy work after code irt does not control may have run on it.
void clearUpperVectorState() noexcept;

}  // namespace irt
