// SPDX-License-Identifier: MIT
//
// Frame-sized blocks, kept for the next frame. Every frame allocates its image and its
// per-pixel arrays afresh (13 MB and 26 MB at 1200 × 900) and frees the last frame's. The
// pages of a block the process has not used yet fault in one by one on first write, and
// on these machines a fault costs about 15 µs: 26 MB is about 6400 of them, 90 ms, more
// than the rest of a frame that reuses its pixels. glibc keeps freed blocks in its heap
// (keepFreedFrameMemory), but the allocations made between two frames (an edit's new
// scene) split them, and the next frame's block then comes from fresh pages.
//
// So blocks of at least kFrameBlockMin bytes are kept here when freed, up to
// kFrameCacheMax bytes in all, and handed out again to a request of exactly the same size:
// frames of one size ask for the same sizes. The oldest kept blocks go back to the heap
// first, and any block not taken again within kFrameBlockAge requests. Smaller blocks go straight
// to operator new / delete. A block of a huge page or more is aligned to one and advised to
// use them (util/allocator.h, adviseHugePages), so even a fresh block (the first frame, a
// resized window) faults in one page per 2 MiB. Thread-safe (a mutex, taken twice a frame per
// array). Under AddressSanitizer a kept block is poisoned, so a use after free is still caught.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace irt {

inline constexpr std::size_t kFrameBlockMin = std::size_t(1) << 20;  ///< 1 MiB
inline constexpr std::size_t kFrameCacheMax = std::size_t(256) << 20;
/// A kept block goes back to the heap once this many requests for frame-sized blocks have
/// come since it was freed (a frame makes three or four): sizes no longer asked for (a
/// window resized) are not held for good.
inline constexpr std::uint64_t kFrameBlockAge = 32;

/// A block of `bytes`, aligned for any standard type: a kept one of that size if any.
void* allocateFrameBlock(std::size_t bytes);
/// Gives back a block from allocateFrameBlock(bytes), with the same `bytes`.
void freeFrameBlock(void* p, std::size_t bytes) noexcept;
/// The bytes kept now, for tests and memory figures.
std::size_t frameBlocksKept();
/// Hands every kept block back to the heap.
void releaseFrameBlocks() noexcept;

/// A standard allocator drawing on the blocks above: for frame-sized arrays.
template <class T>
struct FrameAllocator {
    static_assert(alignof(T) <= __STDCPP_DEFAULT_NEW_ALIGNMENT__);
    using value_type = T;
    FrameAllocator() noexcept = default;
    template <class U>
    FrameAllocator(const FrameAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        if (n > std::size_t(-1) / sizeof(T))
            throw std::bad_array_new_length();
        return static_cast<T*>(allocateFrameBlock(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept { freeFrameBlock(p, n * sizeof(T)); }
    template <class U>
    bool operator==(const FrameAllocator<U>&) const noexcept {
        return true;
    }
};

/// A vector of one value per pixel.
template <class T>
using FrameVector = std::vector<T, FrameAllocator<T>>;

}  // namespace irt
