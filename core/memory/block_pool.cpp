// SPDX-License-Identifier: MIT
#include "memory/block_pool.h"

#include <algorithm>
#include <bit>

#include "util/error.h"

namespace irt {

BlockPool::BlockPool(std::size_t slotBytes, std::size_t alignment, std::size_t slabBytes) {
    if (alignment == 0 || !std::has_single_bit(alignment))
        throw Error("BlockPool: alignment must be a power of two");
    alignment_ = std::max(alignment, alignof(void*));
    slotBytes_ = (std::max(slotBytes, sizeof(void*)) + alignment_ - 1) & ~(alignment_ - 1);
    slotsPerSlab_ = std::max<std::size_t>(1, slabBytes / slotBytes_);
    // The allocation itself, its alignment slack included.
    slabBytes_ = slotsPerSlab_ * slotBytes_ + alignment_;
}

BlockPool::~BlockPool() = default;

void BlockPool::setLive(void* p, bool live) {
    const auto addr = reinterpret_cast<std::uintptr_t>(p);
    auto it = slabOf_.upper_bound(addr);
    if (it == slabOf_.begin())
        throw Error("BlockPool: a pointer outside the pool");
    --it;
    const std::size_t i = (addr - it->first) / slotBytes_;
    Slab& s = slabList_[it->second];
    if (i >= slotsPerSlab_ || (addr - it->first) % slotBytes_ != 0 || s.live[i] == live)
        throw Error("BlockPool: a pointer that is not a slot of this pool, or freed twice");
    s.live[i] = live;
}

void* BlockPool::allocate() {
    std::lock_guard lock(mutex_);
    if (!free_) {
        Slab s;
        s.memory = std::make_unique<std::byte[]>(slabBytes_);
        const auto raw = reinterpret_cast<std::uintptr_t>(s.memory.get());
        s.base = s.memory.get() + ((alignment_ - raw % alignment_) % alignment_);
        s.live.assign(slotsPerSlab_, 0);
        slabOf_[reinterpret_cast<std::uintptr_t>(s.base)] = slabList_.size();
        // Thread the new slots onto the free list, the first slot on top.
        for (std::size_t i = slotsPerSlab_; i-- > 0;) {
            void* slot = s.base + i * slotBytes_;
            *static_cast<void**>(slot) = free_;
            free_ = slot;
        }
        slabList_.push_back(std::move(s));
        slabs_.fetch_add(1, std::memory_order_relaxed);
    }
    void* p = free_;
    free_ = *static_cast<void**>(p);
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
