// SPDX-License-Identifier: MIT
// The capped interp cache (SPEC 7) on the museum walkthrough at a small size: memory()
// is exactly what the trees hold, the cap holds after every frame of a moving camera,
// eviction never breaks the error bound (zero verify violations under a tight cap), never
// frees what the frame just rendered used, and does not depend on the thread count.
#include <algorithm>

#include <gtest/gtest.h>

#include "edit/scene_change.h"
#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "interp_test_util.h"
#include "scene/load.h"

namespace irt {
namespace {

constexpr int kWidth = 96, kHeight = 72;

const SceneDescription& museum() {
    static const SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/museum.json");
    return d;
}

/// The camera of the museum's `walk` path at `frame`: eye and target interpolated
/// linearly between the keyframes around it.
Camera walkCamera(double frame) {
    const SceneDescription& d = museum();
    const auto it = std::find_if(d.paths.begin(), d.paths.end(),
                                 [](const PathDesc& p) { return p.name == "walk"; });
    EXPECT_NE(it, d.paths.end());
    const auto& keys = it->keyframes;
    CameraDesc c = d.camera;
    frame = std::clamp(frame, keys.front().frame, keys.back().frame);
    std::size_t k = 0;
    while (k + 2 < keys.size() && keys[k + 1].frame <= frame) ++k;
    const KeyframeDesc& a = keys[k];
    const KeyframeDesc& b = keys[std::min(k + 1, keys.size() - 1)];
    const double t = b.frame > a.frame ? (frame - a.frame) / (b.frame - a.frame) : 0.0;
    c.eye = a.eye + (b.eye - a.eye) * t;
    c.target = a.target + (b.target - a.target) * t;
    if (a.up)
        c.up = *a.up;
    return Camera(c, kWidth, kHeight);
}

/// The walk sampled every `stride` frames, `count` frames in all.
std::vector<Camera> walk(int count, double stride) {
    std::vector<Camera> cams;
    for (int i = 0; i < count; ++i) cams.push_back(walkCamera(i * stride));
    return cams;
}

TEST(MemoryEviction, AccountingIsExact) {
    const Scene scene(museum());
    InterpRenderer r(scene, smallImageOptions());
    r.render(walkCamera(0), {});
    const CacheMemory m = r.memory();
    const CacheCensus c = r.census();
    EXPECT_GT(c.blocks16 + c.blocks4, 0u);
    EXPECT_GT(c.payloads, 0u);
    EXPECT_EQ(m.cells.live, c.cellBytes);
    EXPECT_EQ(m.interpolants.live, c.interpolantBytes);
    EXPECT_GE(m.cells.reserved, m.cells.live);
    EXPECT_GE(m.interpolants.reserved, m.interpolants.live);
    EXPECT_GT(m.samples.live, 0u);
    EXPECT_GE(m.samples.reserved, m.samples.live);
    EXPECT_GT(m.rayTrees.live, 0u);
}

TEST(MemoryEviction, CapHoldsAfterEveryFrameOfTheWalk) {
    // The cap at the first frame's memory (+1%), the tightest of Fig. 25, with the default age:
    // what two frames left alone is not enough there, so the sweep must go on to age 1.
    const Scene scene(museum());
    const std::vector<Camera> cams = walk(20, 4.0);
    // The uncapped run: the first frame's memory and the whole walk's.
    InterpRenderer free(scene, smallImageOptions());
    std::size_t first = 0;
    for (const Camera& c : cams) {
        const InterpFrame f = free.render(c, {});
        first = first ? first : f.memory.after.live();
        EXPECT_FALSE(f.memory.swept);
    }
    // 1% over it: the first frame can evict nothing (all of it is that frame's), and its
    // bytes can vary with the threads' interleaving: under TSan a second run's first frame
    // came out 1968 bytes over the first run's (the cause is not pinned down yet).
    const std::size_t cap = first + first / 100;
    ASSERT_GT(free.memory().live(), cap + cap / 2) << "the walk must outgrow the cap";

    InterpOptions o = smallImageOptions();
    o.memoryLimitBytes = cap;
    ASSERT_EQ(o.evictAge, 2);
    InterpRenderer capped(scene, o);
    std::uint64_t evicted = 0, freedTrees = 0;
    int toAgeOne = 0;
    for (const Camera& c : cams) {
        const InterpFrame f = capped.render(c, {});
        EXPECT_LE(f.memory.after.live(), cap) << "frame " << capped.frame();
        EXPECT_EQ(f.memory.after.live(), capped.memory().live());
        evicted += f.memory.evictedCells;
        freedTrees += f.memory.freedRayTrees;
        toAgeOne += f.memory.sweptToAge == 1 ? 1 : 0;
        EXPECT_EQ(f.memory.swept, f.memory.sweptToAge != 0);  // a sweep reports its age
        // Exact accounting holds after eviction too.
        const CacheCensus census = capped.census();
        EXPECT_EQ(f.memory.after.cells.live, census.cellBytes);
        EXPECT_EQ(f.memory.after.interpolants.live, census.interpolantBytes);
    }
    EXPECT_GT(evicted, 0u);
    EXPECT_GT(toAgeOne, 0) << "the cap was met at the default age throughout; tighten it";
    // Evicted samples take their ray trees with them (the table is compacted).
    EXPECT_GT(freedTrees, 0u);
}

TEST(MemoryEviction, TightCapHasZeroViolations) {
    const Scene scene(museum());
    const std::vector<Camera> cams = walk(8, 8.0);
    InterpOptions o = smallImageOptions();
    o.memoryLimitBytes = 64 * 1024;  // far under one frame's working set
    o.evictAge = 1;
    InterpRenderer r(scene, o);
    std::uint64_t evicted = 0, interpolated = 0;
    for (const Camera& c : cams) {
        const InterpFrame f = r.render(c, {});
        EXPECT_TRUE(f.memory.swept);
        interpolated += f.paths[size_t(PixelPath::Interpolate)];
        evicted += f.memory.evictedInterpolants;
        const FrameResult base = renderBase(scene, c, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, o.epsilon);
        EXPECT_EQ(v.violations, 0u) << "frame " << r.frame();
    }
    EXPECT_GT(interpolated, 0u);  // eviction leaves interpolation working
    EXPECT_GT(evicted, 0u);
}

TEST(MemoryEviction, NeverEvictsWhatTheLastFrameUsed) {
    const Scene scene(museum());
    InterpOptions o = smallImageOptions();
    o.memoryLimitBytes = 1;  // sweep everything evictable after every frame
    o.evictAge = 1;
    InterpRenderer r(scene, o);
    const Camera cam = walkCamera(20);
    const InterpFrame a = r.render(cam, {});
    const std::uint64_t built = r.totals().interpolantsBuilt;
    const std::uint64_t traced = r.totals().samplesTraced;
    const InterpFrame b = r.render(cam, {});
    EXPECT_EQ(a.frame.image.pixels(), b.frame.image.pixels());
    EXPECT_EQ(a.paths, b.paths);
    // Nothing the first frame used was freed: the second builds and traces nothing.
    EXPECT_EQ(r.totals().interpolantsBuilt, built);
    EXPECT_EQ(r.totals().samplesTraced, traced);
    // Another view evicts the first one's cells; coming back rebuilds them within ε.
    const InterpFrame c = r.render(walkCamera(60), {});
    EXPECT_GT(c.memory.evictedCells + c.memory.evictedInterpolants, 0u);
    const InterpFrame d = r.render(cam, {});
    EXPECT_GT(r.totals().interpolantsBuilt, built);
    const FrameResult base = renderBase(scene, cam, {});
    EXPECT_EQ(verifyFrame(d.frame.image, base.image, o.epsilon).violations, 0u);
}

TEST(MemoryEviction, SweepsAfterAnEditThatDropsTreesHoldingSamples) {
    // The sweep visits only the sample caches that hold samples (a list kept by the builds).
    // Deleting an object drops its trees, caches and all, while they are on that list; the
    // frames after must sweep the rest and nothing else (ASan would see a dropped cache read)
    // and keep both the cap and the bound.
    const SceneDescription& before = museum();
    const Scene scene(before);
    const Camera cams[] = {walkCamera(0), walkCamera(4), walkCamera(8)};
    // The cap just above what these frames hold uncapped, so that nothing is swept before
    // the edit (every sample traced so far is still in its cache) and the frames after it
    // sweep. (+1%: a frame's bytes may differ by a few KB between runs, MemoryEviction.Cap…)
    std::size_t held = 0;
    {
        InterpRenderer free(scene, smallImageOptions());
        for (const Camera& c : cams) held = free.render(c, {}).memory.after.live();
    }
    InterpOptions o = smallImageOptions();
    o.memoryLimitBytes = held + held / 100;
    InterpRenderer r(scene, o);
    for (const Camera& c : cams) EXPECT_FALSE(r.render(c, {}).memory.swept);
    // The walls: at this size the group with the most valid interpolants; the objects after
    // it shift their indices.
    SceneDescription after = before;
    const auto walls = std::find_if(after.objects.begin(), after.objects.end(),
                                    [](const ObjectDesc& d) { return d.name == "walls"; });
    ASSERT_NE(walls, after.objects.end());
    after.objects.erase(walls);
    const Scene edited(after);
    const SceneChange change = diffScenes(before, scene, after, edited);
    ASSERT_TRUE(change.any());
    // The objects deleted have valid interpolants, so their caches hold the samples those
    // were built from.
    int valid = 0;
    for (size_t i = 0; i < change.objectMap.size(); ++i)
        if (change.objectMap[i] < 0)
            r.forEachLeafCell(int(i), [&](int, const FacePair&, const RayCoords&, const RayCoords&,
                                          bool v) { valid += v ? 1 : 0; });
    ASSERT_GT(valid, 0);
    EXPECT_GT(r.applyEdit(edited, change).treesDropped, 0u);
    std::uint64_t evicted = 0;
    // The edit drops every stale sample, so the walk goes on until the cache is over the cap.
    for (int k = 3; k < 16; ++k) {
        const Camera cam = walkCamera(4.0 * k);
        const InterpFrame f = r.render(cam, {});
        EXPECT_LE(f.memory.after.live(), o.memoryLimitBytes) << "frame " << r.frame();
        evicted += f.memory.evictedSamples;
        const FrameResult base = renderBase(edited, cam, {});
        EXPECT_EQ(verifyFrame(f.frame.image, base.image, o.epsilon).violations, 0u)
            << "frame " << r.frame();
    }
    EXPECT_GT(evicted, 0u);  // the frames after the edit swept samples
}

TEST(MemoryEviction, SameImagesForAnyThreadCountUnderACap) {
    const Scene scene(museum());
    const std::vector<Camera> cams = walk(6, 10.0);
    InterpOptions o = smallImageOptions();
    o.memoryLimitBytes = 256 * 1024;
    o.evictAge = 1;
    RenderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    two.tileSize = 5;
    InterpRenderer a(scene, o), b(scene, o);
    for (const Camera& c : cams) {
        const InterpFrame fa = a.render(c, one), fb = b.render(c, two);
        EXPECT_EQ(fa.frame.image.pixels(), fb.frame.image.pixels()) << "frame " << a.frame();
        EXPECT_EQ(fa.memory.evictedCells, fb.memory.evictedCells);
        EXPECT_EQ(fa.memory.evictedInterpolants, fb.memory.evictedInterpolants);
        EXPECT_EQ(fa.memory.after.cells.live, fb.memory.after.cells.live);
    }
}

}  // namespace
}  // namespace irt
