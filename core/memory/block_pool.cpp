// SPDX-License-Identifier: MIT
#include "memory/block_pool.h"

#include <algorithm>
#include <bit>
#include <new>

#include "util/allocator.h"
#include "util/error.h"

namespace irt {

BlockPool::BlockPool(std::size_t slotBytes, std::size_t alignment, std::size_t slabBytes) {
    if (alignment == 0 || !std::has_single_bit(alignment))
        throw Error("BlockPool: alignment must be a power of two");
    alignment_ = std::max(alignment, alignof(void*));
    slotBytes_ = (std::max(slotBytes, sizeof(void*)) + alignment_ - 1) & ~(alignment_ - 1);
    // A power of two, each slab aligned to its size: a slot's slab is its address rounded
    // down, found in one hash lookup.
    slabBytes_ = std::bit_ceil(std::max(slabBytes, slotBytes_));
    slotsPerSlab_ = slabBytes_ / slotBytes_;
}

BlockPool::~BlockPool() = default;

void BlockPool::SlabDelete::operator()(std::byte* p) const {
    ::operator delete(p, std::align_val_t(bytes));
}

void BlockPool::setLive(void* p, bool live) {
    const auto addr = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t base = addr & ~std::uintptr_t(slabBytes_ - 1);
    const auto it = slabOf_.find(base);
    if (it == slabOf_.end())
        throw Error("BlockPool: a pointer outside the pool");
    const std::size_t i = (addr - base) / slotBytes_;
    Slab& s = slabList_[it->second];
    if (i >= slotsPerSlab_ || (addr - base) % slotBytes_ != 0 || s.live[i] == live)
        throw Error("BlockPool: a pointer that is not a slot of this pool, or freed twice");
    s.live[i] = live;
}

bool BlockPool::growsByRegions() const {
    // Slabs are powers of two, so one smaller than a huge page divides it.
    return slabBytes_ < kHugePageBytes &&
           reservedSlabs_.load(std::memory_order_relaxed) * slabBytes_ >= kHugePageBytes;
}

void* BlockPool::allocate() {
    std::lock_guard lock(mutex_);
    void* p = free_;
    if (p) {
        free_ = *static_cast<void**>(p);
    } else {
        // The newest slab's untouched slots go in order, so a new slab costs one allocation
        // (not zeroed, not threaded onto the free list) and its pages are touched as used.
        if (bump_ == bumpEnd_) {
            if (regionNext_ == regionEnd_ && growsByRegions()) {
                std::unique_ptr<std::byte, SlabDelete> region(
                    static_cast<std::byte*>(
                        ::operator new(kHugePageBytes, std::align_val_t(kHugePageBytes))),
                    SlabDelete{kHugePageBytes});
                adviseHugePages(region.get(), kHugePageBytes);
                regions_.push_back(std::move(region));
                regionNext_ = regions_.back().get();
                regionEnd_ = regionNext_ + kHugePageBytes;
                reservedSlabs_.fetch_add(kHugePageBytes / slabBytes_, std::memory_order_relaxed);
            }
            Slab s;
            const bool fromRegion = regionNext_ != regionEnd_;
            if (fromRegion) {
                s.base = regionNext_;  // owned by regions_
            } else {
                s.base = static_cast<std::byte*>(
                    ::operator new(slabBytes_, std::align_val_t(slabBytes_)));
                s.memory = std::unique_ptr<std::byte, SlabDelete>(s.base, SlabDelete{slabBytes_});
            }
            s.live.assign(slotsPerSlab_, 0);
            std::byte* base = s.base;
            // Listed, then mapped, then used: a throw on the way leaves no slot handed out
            // from a slab the pool cannot find.
            slabList_.push_back(std::move(s));
            if (fromRegion)
                regionNext_ += slabBytes_;
            else
                reservedSlabs_.fetch_add(1, std::memory_order_relaxed);
            slabs_.fetch_add(1, std::memory_order_relaxed);
            slabOf_.emplace(reinterpret_cast<std::uintptr_t>(base), slabList_.size() - 1);
            bump_ = base;
            bumpEnd_ = base + slotsPerSlab_ * slotBytes_;
        }
        p = bump_;
        bump_ += slotBytes_;
    }
    setLive(p, true);
    live_.fetch_add(1, std::memory_order_relaxed);
    return p;
}

void BlockPool::deallocate(void* p) {
    if (!p)
        return;
    std::lock_guard lock(mutex_);
    setLive(p, false);
    *static_cast<void**>(p) = free_;
    free_ = p;
    live_.fetch_sub(1, std::memory_order_relaxed);
}

void* BlockPool::liveSlot(std::size_t i) const {
    const Slab& s = slabList_[i / slotsPerSlab_];
    const std::size_t k = i % slotsPerSlab_;
    return s.live[k] ? s.base + k * slotBytes_ : nullptr;
}

}  // namespace irt
