// SPDX-License-Identifier: MIT
//
// The fast path (SPEC 5) on walks nobody chose: short random camera walks through every
// bundled scene, the adversarial ones included, each frame verified against base. The
// bundled walks (museum, occluder) keep to the paths their scenes were made for; these
// graze mirrors and glass, cross CSG and textured faces and put the eye inside objects.
// The frames must stay within ε whatever the id buffer says, since each fast pixel checks
// that its own eye ray lies in the cell it was given: a second run draws every polygon
// grown by up to three times its size, in a random order, so that most pixels are given
// a wrong cell. A third run caps the cache far below a frame's needs, and a fourth moves
// every scene millions of units from the origin.
// IRT_RANDOM_WALKS=N runs N walks per scene instead of the few CTest runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "gl/id_buffer.h"
#include "interp/interp_renderer.h"
#include "interp/reprojection.h"
#include "interp/verify.h"
#include "interp_test_util.h"
#include "reproj_test_util.h"
#include "scene/load.h"

namespace irt {
namespace {

/// An id buffer that lies: each polygon grown about its centroid by a random factor of 1 to
/// 3, the polygons drawn in a random order (the last one drawn wins a pixel, as in GL).
class HostileRasterizer final : public IdRasterizer {
public:
    explicit HostileRasterizer(std::uint64_t seed) : rng_(seed) {}
    IdImage rasterize(int width, int height, std::span<const IdPolygon> polygons) override {
        std::vector<IdPolygon> grown;
        std::uniform_real_distribution<double> scale(1.0, 3.0);
        for (const IdPolygon& p : polygons)
            grown.push_back(testing::scaledAboutCentroid(p, scale(rng_)));
        std::shuffle(grown.begin(), grown.end(), rng_);
        return testing::rasterizeOnCpu(width, height, grown);
    }
    std::string description() const override { return "hostile: grown, shuffled polygons"; }

private:
    std::mt19937_64 rng_;
};

struct WalkOutcome {
    std::uint64_t violations = 0;
    std::uint64_t fast = 0;     ///< fast pixels over the walk
    std::uint64_t evicted = 0;  ///< cells evicted over the walk (under a cap)
    double maxRatio = 0.0;
    std::string where;  ///< the first frame with a violation
};

/// `frames` frames from a random start near the scene's camera, the eye and the target each
/// taking a random step of up to `step` scene sizes per frame; the cache capped at
/// `memoryLimit` bytes (0: no cap).
WalkOutcome randomWalk(const SceneDescription& d, const Scene& scene, std::uint64_t seed,
                       int frames, double step, double epsilon, IdRasterizer* gl,
                       std::size_t memoryLimit) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto jitter = [&](double r) { return Vec3{u(rng), u(rng), u(rng)} * r; };
    const double size = glm::length(scene.bounds().diagonal());
    std::unique_ptr<IdRasterizer> ids;
    if (gl)
        ids = std::make_unique<BorrowedRasterizer>(*gl);
    else
        ids = std::make_unique<HostileRasterizer>(seed);
    InterpOptions o = smallImageOptions();
    o.epsilon = epsilon;
    o.memoryLimitBytes = memoryLimit;
    o.evictAge = 1;
    InterpRenderer renderer(scene, o);
    renderer.setIdRasterizer(std::move(ids));
    CameraDesc c = d.camera;
    c.eye += jitter(0.15 * size);
    c.target += jitter(0.15 * size);
    WalkOutcome out;
    for (int k = 0; k < frames; ++k) {
        if (glm::length(c.target - c.eye) < 1e-3 * size)
            c.target = c.eye + Vec3(0, 0, -1);
        const Camera camera(c, 64, 48);
        const InterpFrame f = renderer.render(camera, {});
        const FrameResult base = renderBase(scene, camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, epsilon);
        if (v.violations > 0 && out.violations == 0)
            out.where = "frame " + std::to_string(k) + ", eye (" + std::to_string(c.eye.x) + ", " +
                        std::to_string(c.eye.y) + ", " + std::to_string(c.eye.z) + ")";
        out.violations += v.violations;
        out.maxRatio = std::max(out.maxRatio, v.maxRatio);
        out.fast += f.paths[size_t(PixelPath::Fast)];
        out.evicted += f.memory.evictedCells;
        c.eye += jitter(step * size);
        c.target += jitter(step * size);
    }
    return out;
}

/// Walks through every bundled scene, moved by `offset`, with the id buffer of `gl` (null: a
/// hostile one) and the cache capped at `memoryLimit` bytes (0: no cap); their fast pixels
/// and evicted cells.
WalkOutcome walkEveryScene(IdRasterizer* gl, std::size_t memoryLimit = 0,
                           const Vec3& offset = Vec3(0.0)) {
    const char* env = std::getenv("IRT_RANDOM_WALKS");
    const int walks = env ? std::max(1, std::atoi(env)) : 3;  // one for each epsilon
    WalkOutcome all;
    int scenes = 0;
    for (const auto& entry : std::filesystem::directory_iterator(IRT_SOURCE_DIR "/scenes")) {
        if (entry.path().extension() != ".json")
            continue;
        const SceneDescription d = movedBy(loadScene(entry.path()), offset);
        const Scene scene(d);
        ++scenes;
        for (int w = 0; w < walks; ++w) {
            const std::uint64_t seed = 20261215u + 7919u * std::uint64_t(w);
            const double epsilon = w % 3 == 0 ? 0.05 : (w % 3 == 1 ? 0.1 : 0.5);
            const WalkOutcome o = randomWalk(d, scene, seed, 4, 0.01, epsilon, gl, memoryLimit);
            EXPECT_EQ(o.violations, 0u)
                << entry.path().filename() << ", walk " << w << " (seed " << seed << ", epsilon "
                << epsilon << "): " << o.where << ", max ratio " << o.maxRatio;
            all.fast += o.fast;
            all.evicted += o.evicted;
        }
    }
    EXPECT_GT(scenes, 20);
    return all;
}

TEST(ReprojRandomWalk, EveryBundledSceneStaysWithinEpsilon) {
    std::string why;
    const std::unique_ptr<IdRasterizer> gl = createHeadlessIdRasterizer(&why);
    if (!gl)
        GTEST_SKIP() << "no GL context: " << why;
    EXPECT_GT(walkEveryScene(gl.get()).fast, 0u);  // the walks did take the fast path
}

// Far from the origin the id buffer's float vertices are a quarter unit apart and the float
// rays Embree traverses with lie far off the double ones: the fast pixels and the base
// tracer must still agree.
TEST(ReprojRandomWalk, EveryBundledSceneMovedFarOutStaysWithinEpsilon) {
    std::string why;
    const std::unique_ptr<IdRasterizer> gl = createHeadlessIdRasterizer(&why);
    if (!gl)
        GTEST_SKIP() << "no GL context: " << why;
    EXPECT_GT(walkEveryScene(gl.get(), 0, Vec3(3e6, -2e6, 1e6)).fast, 0u);
}

TEST(ReprojRandomWalk, AnIdBufferThatLiesCostsSpeedNotAccuracy) {
    EXPECT_GT(walkEveryScene(nullptr).fast, 0u);
}

// SPEC 7 under the fast path: a cap far below what a frame uses evicts, between frames,
// all that the last frame did not touch, so the next frame reprojects cells whose
// neighbours, parents' siblings and samples may be gone.
TEST(ReprojRandomWalk, UnderATightMemoryCapStaysWithinEpsilon) {
    std::string why;
    const std::unique_ptr<IdRasterizer> gl = createHeadlessIdRasterizer(&why);
    if (!gl)
        GTEST_SKIP() << "no GL context: " << why;
    const WalkOutcome all = walkEveryScene(gl.get(), 64 * 1024);
    EXPECT_GT(all.fast, 0u);
    EXPECT_GT(all.evicted, 0u);
}

}  // namespace
}  // namespace irt
