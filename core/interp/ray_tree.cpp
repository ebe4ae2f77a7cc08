// SPDX-License-Identifier: MIT
#include "interp/ray_tree.h"

#include <algorithm>
#include <mutex>
#include <new>
#include <type_traits>
#include <unordered_set>

namespace irt {
namespace {

/// splitmix64's finaliser: a cheap, well-mixing step for combining fields.
std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
    std::uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2));
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

std::uint64_t childHash(const RayTree* child) {
    return child ? child->hash : 0x5bd1e995ull;
}

std::uint64_t structuralHash(const RayTree& n) {
    std::uint64_t h = mix(0, static_cast<std::uint32_t>(n.object));
    h = mix(h, static_cast<std::uint32_t>(n.face));
    h = mix(h, n.tir ? 1 : 2);
    h = mix(h, n.lights.size());
    for (const LightStatus& l : n.lights) h = mix(h, static_cast<std::uint32_t>(l.code()));
    h = mix(h, childHash(n.reflected));
    return mix(h, childHash(n.refracted));
}

bool sameNode(const RayTree& a, const RayTree& b) {
    return a.hash == b.hash && a.object == b.object && a.face == b.face && a.tir == b.tir &&
           a.reflected == b.reflected && a.refracted == b.refracted &&
           std::equal(a.lights.begin(), a.lights.end(), b.lights.begin(), b.lights.end());
}

struct NodeHash {
    std::size_t operator()(const RayTree* n) const { return static_cast<std::size_t>(n->hash); }
};
struct NodeEqual {
    bool operator()(const RayTree* a, const RayTree* b) const { return sameNode(*a, *b); }
};

/// The standard allocator, adding what it hands out to a byte count (a shard's, read and
/// written under the shard's lock), so that the sets' nodes and buckets are counted exactly.
template <typename T>
struct CountingAllocator {
    using value_type = T;
    std::size_t* bytes;

    explicit CountingAllocator(std::size_t* count) : bytes(count) {}
    template <typename U>
    CountingAllocator(const CountingAllocator<U>& other) : bytes(other.bytes) {}

    T* allocate(std::size_t n) {
        *bytes += n * sizeof(T);
        return std::allocator<T>().allocate(n);
    }
    void deallocate(T* p, std::size_t n) {
        *bytes -= n * sizeof(T);
        std::allocator<T>().deallocate(p, n);
    }
    template <typename U>
    bool operator==(const CountingAllocator<U>& other) const {
        return bytes == other.bytes;
    }
};

}  // namespace

/// One lock, one hash set and one bump arena (nodes and their light arrays, never freed
/// until the table is). Aligned apart so that shards do not share cache lines. Chunks
/// double from kFirstChunkBytes up to kChunkBytes, so that a small table (a small image,
/// or one just compacted) does not hold 64 shards' worth of large chunks.
struct alignas(64) RayTreeTable::Shard {
    static constexpr std::size_t kFirstChunkBytes = 1024;
    static constexpr std::size_t kChunkBytes = 64 * 1024;

    std::mutex mutex;
    std::size_t setBytes = 0;  ///< the set's nodes and bucket array, exactly
    std::unordered_set<const RayTree*, NodeHash, NodeEqual, CountingAllocator<const RayTree*>> set{
        0, NodeHash(), NodeEqual(), CountingAllocator<const RayTree*>(&setBytes)};
    std::vector<std::unique_ptr<std::byte[]>> chunks;
    std::vector<std::unique_ptr<std::byte[]>> large;  ///< nodes with very many lights
    std::size_t chunkBytes = 0;                       ///< the size of chunks.back()
    std::size_t used = 0;                             ///< bytes used in chunks.back()
    std::size_t arenaBytes = 0;

    void* allocate(std::size_t size) {
        size = (size + alignof(RayTree) - 1) & ~(alignof(RayTree) - 1);
        if (size > kChunkBytes / 4) {
            large.push_back(std::make_unique<std::byte[]>(size));
            arenaBytes += size;
            return large.back().get();
        }
        if (used + size > chunkBytes) {
            chunkBytes = chunkBytes ? std::min(2 * chunkBytes, kChunkBytes) : kFirstChunkBytes;
            while (chunkBytes < size) chunkBytes *= 2;
            chunks.push_back(std::make_unique<std::byte[]>(chunkBytes));
            arenaBytes += chunkBytes;
            used = 0;
        }
        void* p = chunks.back().get() + used;
        used += size;
        return p;
    }
};

RayTreeTable::RayTreeTable() : shards_(new Shard[std::size_t{1} << kShardBits]) {
    background_ = intern(RayTree());
}

RayTreeTable::~RayTreeTable() = default;

const RayTree* RayTreeTable::intern(const RayTree& node) {
    RayTree key = node;
    key.hash = structuralHash(node);
    Shard& shard = shards_[key.hash >> (64 - kShardBits)];
    std::lock_guard lock(shard.mutex);
    if (auto it = shard.set.find(&key); it != shard.set.end())
        return *it;
    // Arena storage is never destroyed, only freed.
    static_assert(std::is_trivially_destructible_v<RayTree>);
    static_assert(alignof(LightStatus) <= alignof(RayTree) &&
                  sizeof(RayTree) % alignof(LightStatus) == 0);
    const std::size_t lightBytes = key.lights.size() * sizeof(LightStatus);
    std::byte* storage = static_cast<std::byte*>(shard.allocate(sizeof(RayTree) + lightBytes));
    LightStatus* lights = reinterpret_cast<LightStatus*>(storage + sizeof(RayTree));
    std::uninitialized_copy(key.lights.begin(), key.lights.end(), lights);
    key.lights = std::span<const LightStatus>(lights, key.lights.size());
    const RayTree* stored = new (storage) RayTree(key);
    shard.set.insert(stored);
    return stored;
}

std::size_t RayTreeTable::size() const {
    std::size_t n = 0;
    for (std::size_t s = 0; s < (std::size_t{1} << kShardBits); ++s) {
        std::lock_guard lock(shards_[s].mutex);
        n += shards_[s].set.size();
    }
    return n;
}

std::size_t RayTreeTable::bytes() const {
    std::size_t n = sizeof(*this) + (std::size_t{1} << kShardBits) * sizeof(Shard);
    for (std::size_t s = 0; s < (std::size_t{1} << kShardBits); ++s) {
        Shard& shard = shards_[s];
        std::lock_guard lock(shard.mutex);
        n += shard.arenaBytes + shard.setBytes +
             (shard.chunks.capacity() + shard.large.capacity()) *
                 sizeof(std::unique_ptr<std::byte[]>);
    }
    return n;
}

const RayTree* RayTreeCopier::operator()(const RayTree* tree) {
    if (!tree)
        return nullptr;
    if (auto it = memo_.find(tree); it != memo_.end())
        return it->second;
    // Children first, so that the node is interned with the new table's child pointers;
    // the structural hash is the same, as children contribute hashes, not addresses.
    RayTree node = *tree;
    node.reflected = (*this)(tree->reflected);
    node.refracted = (*this)(tree->refracted);
    const RayTree* copy = into_.intern(node);
    memo_.emplace(tree, copy);
    return copy;
}

RayTreeBuilder::RayTreeBuilder(int object, int face, int lightCount) {
    node_.object = object;
    node_.face = face;
    const auto n = static_cast<std::size_t>(std::max(lightCount, 0));
    if (n > kInlineLights) {
        heap_.resize(n);
        lights_ = heap_;
    } else {
        lights_ = std::span<LightStatus>(inline_.data(), n);
    }
    node_.lights = lights_;
}

}  // namespace irt
