// SPDX-License-Identifier: MIT
//
// Fixed-size slots carved from large slabs (SPEC 7): the linetree cache's cells,
// interpolants and samples live in these, so the memory they hold is known exactly (the
// slabs allocated) and a clock sweep can visit them block by block. A pool hands out slots
// of one size; freed slots go on a free list and are reused before the newest slab's unused
// slots, and those before a new slab is made.
// Slabs are kept until the pool dies, so reservedBytes() is the high-water mark of
// liveBytes() rounded up to slabs, and it stays flat once eviction holds the live bytes.
//
// Huge pages. Once a pool holds a huge page's worth of slabs (2 MiB: the linetree cache's
// pools on any real walk), it takes its new slabs from regions of one huge page, aligned to
// it and advised to use one (util/allocator.h), carved into slabs as they are needed; a
// region counts as reserved in full from the start, since the kernel backs it whole. Its
// first writes then fault once per 2 MiB, not once per 4 KiB (on the museum walk's first
// frame, tens of thousands of faults at 10–15 µs each on these virtual machines). Smaller
// pools keep single slabs, so a small cache does not hold 2 MiB per pool.
//
// Concurrency. allocate and deallocate take the pool's lock (they run once per cell block,
// interpolant or traced sample, never per pixel). It is a spin lock (oneTBB's, which yields
// when it has to wait long): what it guards takes tens of nanoseconds, and with a futex
// mutex two threads freeing samples in a sweep spent more time in futex system calls than
// in the pool itself. The byte counters are relaxed atomics,
// exact whenever no allocation is in flight. Slot enumeration (liveSlot) must not overlap
// allocate or deallocate.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include <oneapi/tbb/spin_mutex.h>

namespace irt {

class BlockPool {
public:
    static constexpr std::size_t kDefaultSlabBytes = std::size_t(1) << 18;

    /// Slots of slotBytes (rounded up to a multiple of alignment, at least a pointer), in
    /// slabs of slabBytes rounded up to a power of two (at least one slot).
    BlockPool(std::size_t slotBytes, std::size_t alignment,
              std::size_t slabBytes = kDefaultSlabBytes);
    ~BlockPool();
    BlockPool(const BlockPool&) = delete;
    BlockPool& operator=(const BlockPool&) = delete;

    /// An uninitialised slot. Thread-safe.
    void* allocate();
    /// Returns a slot from allocate() (its object already destroyed). Thread-safe.
    void deallocate(void* p);

    std::size_t slotBytes() const { return slotBytes_; }
    std::size_t slotsPerSlab() const { return slotsPerSlab_; }
    /// Bytes of every slab and region allocated: what the pool holds from the system.
    std::size_t reservedBytes() const {
        return reservedSlabs_.load(std::memory_order_relaxed) * slabBytes_;
    }
    /// Bytes of the slots in use.
    std::size_t liveBytes() const { return live_.load(std::memory_order_relaxed) * slotBytes_; }
    /// reservedBytes() − liveBytes(): slots on the free list, the newest slab's slots not
    /// yet handed out, and slab tails.
    std::size_t freeBytes() const { return reservedBytes() - liveBytes(); }
    std::size_t liveSlots() const { return live_.load(std::memory_order_relaxed); }
    /// Slots in all slabs (live or not): the range of slot(i).
    std::size_t slotCapacity() const {
        return slabs_.load(std::memory_order_relaxed) * slotsPerSlab_;
    }
    /// Slot i in slab order (i < slotCapacity()) if it is live, else null. Not thread-safe
    /// against allocate/deallocate.
    void* liveSlot(std::size_t i) const;

private:
    /// Sets p's live flag (the mutex held).
    void setLive(void* p, bool live);
    /// Whether new slabs come from huge-page regions (the mutex held).
    bool growsByRegions() const;

    struct SlabDelete {
        std::size_t bytes;  ///< the slab's size, which is also its alignment
        void operator()(std::byte* p) const;
    };
    struct Slab {
        std::unique_ptr<std::byte, SlabDelete> memory;  ///< aligned to its size
        std::vector<std::uint8_t> live;                 ///< one flag per slot
        std::byte* base = nullptr;                      ///< memory.get()
    };

    std::size_t slotBytes_, alignment_, slotsPerSlab_, slabBytes_;
    tbb::spin_mutex mutex_;
    std::vector<Slab> slabList_;
    std::unordered_map<std::uintptr_t, std::size_t> slabOf_;  ///< base → index in slabList_
    void* free_ = nullptr;                                    ///< free list through the slots
    std::byte *bump_ = nullptr, *bumpEnd_ = nullptr;          ///< the newest slab's unused slots
    std::vector<std::unique_ptr<std::byte, SlabDelete>> regions_;  ///< huge-page regions
    std::byte *regionNext_ = nullptr, *regionEnd_ = nullptr;  ///< the newest region's free slabs
    /// Slabs listed (slotCapacity), and slabs held from the system: listed standalone
    /// ones plus every slab of every region (reservedBytes).
    std::atomic<std::size_t> slabs_{0}, reservedSlabs_{0}, live_{0};
};

}  // namespace irt
