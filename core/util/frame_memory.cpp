// SPDX-License-Identifier: MIT
#include "util/frame_memory.h"

#include <cstdint>
#include <deque>
#include <mutex>
#include <new>

#include "util/allocator.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang before 21 does not define __SANITIZE_ADDRESS__
#define IRT_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(IRT_ASAN)
#include <sanitizer/asan_interface.h>
#define IRT_POISON(p, n) ASAN_POISON_MEMORY_REGION(p, n)
#define IRT_UNPOISON(p, n) ASAN_UNPOISON_MEMORY_REGION(p, n)
#else
#define IRT_POISON(p, n) ((void)(p), (void)(n))
#define IRT_UNPOISON(p, n) ((void)(p), (void)(n))
#endif

namespace irt {
namespace {

/// A block of at least a huge page is aligned to one and advised to use them
/// (adviseHugePages): a frame's arrays then fault in 512 times fewer pages the first time.
bool hugeBlock(std::size_t bytes) {
    return bytes >= kHugePageBytes;
}

void* newBlock(std::size_t bytes) {
    if (!hugeBlock(bytes))
        return ::operator new(bytes);
    void* p = ::operator new(bytes, std::align_val_t(kHugePageBytes));
    adviseHugePages(p, bytes);
    return p;
}

void deleteBlock(void* p, std::size_t bytes) noexcept {
    if (hugeBlock(bytes))
        ::operator delete(p, std::align_val_t(kHugePageBytes));
    else
        ::operator delete(p);
}

struct KeptBlock {
    void* p;
    std::size_t bytes;
    std::uint64_t freedAt;  ///< FrameBlockCache::requests when it was freed
};

struct FrameBlockCache {
    std::mutex mutex;
    std::deque<KeptBlock> kept;  ///< oldest first
    std::size_t bytes = 0;
    std::uint64_t requests = 0;  ///< requests for frame-sized blocks so far
};

/// Hands the front block back to the heap (c's lock held).
void releaseOldest(FrameBlockCache& c) {
    const KeptBlock oldest = c.kept.front();
    c.kept.pop_front();
    c.bytes -= oldest.bytes;
    IRT_UNPOISON(oldest.p, oldest.bytes);
    deleteBlock(oldest.p, oldest.bytes);
}

FrameBlockCache& cache() {
    // Never destroyed: an image in static storage may be freed after main returns.
    static FrameBlockCache* c = new FrameBlockCache;
    return *c;
}

}  // namespace

void* allocateFrameBlock(std::size_t bytes) {
    if (bytes >= kFrameBlockMin) {
        FrameBlockCache& c = cache();
        std::lock_guard lock(c.mutex);
        ++c.requests;
        // Blocks no request has wanted for a while (the sizes of a window before a resize)
        // go back to the heap.
        while (!c.kept.empty() && c.kept.front().freedAt + kFrameBlockAge < c.requests)
            releaseOldest(c);
        // The newest of the size: the likeliest to be in the cache and the TLB still.
        for (auto it = c.kept.rbegin(); it != c.kept.rend(); ++it) {
            if (it->bytes != bytes)
                continue;
            void* p = it->p;
            c.bytes -= bytes;
            c.kept.erase(std::next(it).base());
            IRT_UNPOISON(p, bytes);
            return p;
        }
    }
    return newBlock(bytes);
}

void freeFrameBlock(void* p, std::size_t bytes) noexcept {
    if (!p)
        return;
    if (bytes < kFrameBlockMin || bytes > kFrameCacheMax) {
        deleteBlock(p, bytes);
        return;
    }
    FrameBlockCache& c = cache();
    std::lock_guard lock(c.mutex);
    while (c.bytes + bytes > kFrameCacheMax) releaseOldest(c);
    try {
        c.kept.push_back({p, bytes, c.requests});
    } catch (...) {  // no memory for the list: not kept
        deleteBlock(p, bytes);
        return;
    }
    c.bytes += bytes;
    IRT_POISON(p, bytes);
}

std::size_t frameBlocksKept() {
    FrameBlockCache& c = cache();
    std::lock_guard lock(c.mutex);
    return c.bytes;
}

void releaseFrameBlocks() noexcept {
    std::deque<KeptBlock> kept;
    {
        FrameBlockCache& c = cache();
        std::lock_guard lock(c.mutex);
        kept.swap(c.kept);
        c.bytes = 0;
    }
    for (const KeptBlock& b : kept) {
        IRT_UNPOISON(b.p, b.bytes);
        deleteBlock(b.p, b.bytes);
    }
}

}  // namespace irt
