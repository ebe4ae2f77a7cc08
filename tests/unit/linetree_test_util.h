// SPDX-License-Identifier: MIT
//
// What the linetree and LatticeCache tests share: the tree over a payload that counts how
// many are alive, the face pair they build it on, and a double's bits for exact comparison.
#pragma once

#include <atomic>
#include <bit>
#include <cstdint>

#include "linetree/face_pair.h"
#include "linetree/linetree.h"

namespace irt::testing {

/// A test payload that counts how many are alive.
struct Tag {
    static inline std::atomic<int> alive{0};
    explicit Tag(std::uint64_t v) : value(v) { alive.fetch_add(1); }
    ~Tag() { alive.fetch_sub(1); }
    Tag(const Tag&) = delete;
    Tag& operator=(const Tag&) = delete;
    std::uint64_t value;
};

using Tree = Linetree<Tag>;
using Cell = Tree::Cell;

inline FacePair testPair() {
    return makeFacePairs(Bounds3({-1.3, 0.2, 4}, {2.9, 0.7, 5.1}), 1e-4)[5];
}

inline std::uint64_t bits(double x) {
    return std::bit_cast<std::uint64_t>(x);
}

}  // namespace irt::testing
