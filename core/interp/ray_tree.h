// SPDX-License-Identifier: MIT
//
// Ray trees (SPEC 4.1): what a sample ray saw, without any positions. A node holds the
// object and face the ray hit, what happened for each light of the scene (lit, blocked by
// an occluder, or facing away so that no shadow ray was cast), whether total internal
// reflection happened, and the trees of the reflected and refracted rays. An interpolant
// is valid only if its 16 sample rays have the same tree.
//
// Trees are hash-consed: a RayTreeTable stores each distinct tree once and hands out a
// canonical pointer, so comparing two trees is one pointer comparison. Nodes are interned
// bottom up (children first), and a node's children are compared by pointer. The hash is
// structural (children contribute their stored hashes, not their addresses), so the
// table's contents do not depend on allocation or timing.
//
// A ray that hits nothing has the tree RayTreeTable::background(): object kMiss, no lights,
// no children. A null child pointer means no such ray was traced (the material does not
// reflect or refract, or the depth limit was reached); background() means one was traced
// and left the scene.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

namespace irt {

/// What one light contributes at a hit point, as far as the ray tree is concerned.
class LightStatus {
public:
    enum class Kind : std::uint8_t { Lit, Blocked, FacingAway };

    /// FacingAway: N·L ≤ 0, no shadow ray.
    constexpr LightStatus() = default;
    static constexpr LightStatus lit() { return LightStatus(kLit); }
    /// Which object blocked the shadow ray is not part of the tree: samples in one shadow
    /// often name different occluders (a ceiling of beams), and each Sample keeps its own
    /// for the umbra proof (interp_build.cpp).
    static constexpr LightStatus blocked() { return LightStatus(kBlocked); }
    static constexpr LightStatus facingAway() { return LightStatus(kFacingAway); }

    constexpr Kind kind() const {
        return code_ == kBlocked ? Kind::Blocked : code_ == kLit ? Kind::Lit : Kind::FacingAway;
    }
    /// One int per status: 0 blocked, −1 lit, −2 facing away.
    constexpr std::int32_t code() const { return code_; }
    constexpr bool operator==(const LightStatus&) const = default;

private:
    static constexpr std::int32_t kBlocked = 0;
    static constexpr std::int32_t kLit = -1;
    static constexpr std::int32_t kFacingAway = -2;
    explicit constexpr LightStatus(std::int32_t code) : code_(code) {}
    std::int32_t code_ = kFacingAway;
};

/// One node of a ray tree. As an argument to RayTreeTable::intern, lights may point into
/// any storage and hash is ignored; an interned node owns its lights through the table.
struct RayTree {
    static constexpr int kMiss = -1;

    int object = kMiss;  ///< index into Scene::objects(), or kMiss for a ray that hit nothing
    int face = -1;       ///< face index within the object
    bool tir = false;    ///< total internal reflection: the refracted ray became a reflection
    const RayTree* reflected = nullptr;   ///< interned; nullptr when no reflected ray was traced
    const RayTree* refracted = nullptr;   ///< interned; nullptr when no refracted ray was traced
    std::span<const LightStatus> lights;  ///< one per scene light, in order; empty on a miss
    std::uint64_t hash = 0;               ///< structural hash, set by RayTreeTable::intern

    bool isMiss() const { return object == kMiss; }
};

/// The hash-consing store of ray trees. Thread-safe: any number of threads may intern at
/// once (the table is split into independently locked shards). Pointers stay valid for the
/// table's lifetime; nothing is ever removed (RayTreeCopier compacts into a fresh table).
class RayTreeTable {
public:
    RayTreeTable();
    ~RayTreeTable();
    RayTreeTable(const RayTreeTable&) = delete;
    RayTreeTable& operator=(const RayTreeTable&) = delete;

    /// The canonical node equal to node: same object, face, tir, lights, and the same
    /// (canonical) child pointers. node's children must come from this table.
    const RayTree* intern(const RayTree& node);
    /// The tree of a ray that hits nothing.
    const RayTree* background() const { return background_; }

    /// Distinct nodes stored, background() included.
    std::size_t size() const;
    /// Memory held, exactly: the arena chunks (nodes and light arrays) and the hash sets.
    std::size_t bytes() const;

private:
    struct Shard;
    static constexpr int kShardBits = 6;

    std::unique_ptr<Shard[]> shards_;
    const RayTree* background_ = nullptr;
};

/// Copies trees of another table into `into`, each distinct node once (a memo from the
/// other table's nodes to the copies). This is how a table is compacted: the trees still
/// pointed to are copied into a fresh table, and the old one, with every tree nothing
/// points to any more, is dropped. The source table must outlive the copier's use.
class RayTreeCopier {
public:
    explicit RayTreeCopier(RayTreeTable& into) : into_(into) {}
    RayTreeCopier(const RayTreeCopier&) = delete;
    RayTreeCopier& operator=(const RayTreeCopier&) = delete;

    /// The copy of tree in `into` (null stays null).
    const RayTree* operator()(const RayTree* tree);

private:
    RayTreeTable& into_;
    std::unordered_map<const RayTree*, const RayTree*> memo_;
};

/// Collects one node while the tracer shades a hit, then interns it once its children are
/// known. Light statuses live inside the builder for up to kInlineLights lights (no
/// allocation per shadow ray or per node), on the heap beyond that. Lights start as
/// FacingAway. Not copyable: node() views the builder's own storage.
class RayTreeBuilder {
public:
    static constexpr int kInlineLights = 16;

    RayTreeBuilder(int object, int face, int lightCount);
    RayTreeBuilder(const RayTreeBuilder&) = delete;
    RayTreeBuilder& operator=(const RayTreeBuilder&) = delete;

    void setLight(int light, LightStatus status) { lights_[light] = status; }
    void setTir(bool tir) { node_.tir = tir; }
    void setReflected(const RayTree* child) { node_.reflected = child; }
    void setRefracted(const RayTree* child) { node_.refracted = child; }

    /// The node as built so far, viewing this builder's light storage.
    const RayTree& node() const { return node_; }
    const RayTree* intern(RayTreeTable& table) const { return table.intern(node_); }

private:
    RayTree node_;
    std::array<LightStatus, kInlineLights> inline_{};
    std::vector<LightStatus> heap_;
    std::span<LightStatus> lights_;
};

}  // namespace irt
