// SPDX-License-Identifier: MIT
//
// The fast path in the renderer (SPEC 5): over a walk in which an occluder comes into
// view, fast pixels appear from the second frame on, cells the occluder hides are culled,
// every frame stays within ε of base, and the frames are the same for any thread count.
// Skipped where no GL context can be made.
#include <gtest/gtest.h>

#include "gl/id_buffer.h"
#include "interp/interp_renderer.h"
#include "interp/reprojection.h"
#include "interp/verify.h"
#include "interp_test_util.h"
#include "render/camera_path.h"
#include "reproj_test_util.h"
#include "scene/load.h"

namespace irt {
namespace {

struct Walk {
    std::vector<InterpFrame> frames;
};

/// A rasterizer on the CPU that draws every polygon grown by 1.5 pixels: far worse than any
/// GL rounding of a pixel centre on an edge. Ids and pixel centres as IdBuffer's.
class GrownRasterizer final : public IdRasterizer {
public:
    IdImage rasterize(int width, int height, std::span<const IdPolygon> polygons) override {
        std::vector<IdPolygon> grown;
        for (const IdPolygon& p : polygons) {
            const Vec2 c = testing::vertexCentroid(p);
            // Scale about the centroid until each edge's line moves out by 1.5 px.
            double inner = kInfinity;
            for (int k = 0; k < p.count; ++k) {
                const Vec2 a = p.v[k], b = p.v[(k + 1) % p.count];
                const Vec2 e = b - a;
                const double len = glm::length(e);
                if (len > 0.0)
                    inner = std::min(inner, std::abs(e.x * (c.y - a.y) - e.y * (c.x - a.x)) / len);
            }
            const double s = inner > 0.0 && std::isfinite(inner) ? 1.0 + 1.5 / inner : 1.0;
            grown.push_back(testing::scaledAboutCentroid(p, s));
        }
        return testing::rasterizeOnCpu(width, height, grown);
    }
    std::string description() const override { return "grown polygons (CPU)"; }
};

Walk walk(const SceneDescription& d, const Scene& scene, int threads, int tileSize,
          bool betweenPlanes = true, bool toHitPlane = true, bool grown = false) {
    std::string why;
    std::unique_ptr<IdRasterizer> r;
    if (grown)
        r = std::make_unique<GrownRasterizer>();
    else
        r = createHeadlessIdRasterizer(&why);
    if (!r)
        return {};
    InterpOptions o = smallImageOptions();
    o.epsilon = 0.1;
    o.reprojectBetweenPlanes = betweenPlanes;
    o.reprojectToHitPlane = toHitPlane;
    InterpRenderer renderer(scene, o);
    renderer.setIdRasterizer(std::move(r));
    RenderOptions ro;
    ro.threads = threads;
    ro.tileSize = tileSize;
    Walk w;
    const PathDesc& path = d.paths.front();
    for (int k = 0; k < 5; ++k) {
        const Camera camera(cameraOnPath(path, d.camera, pathTime(path, k, 5)), 160, 120);
        w.frames.push_back(renderer.render(camera, ro));
    }
    return w;
}

TEST(ReprojRenderer, OccluderComingIntoViewStaysWithinEpsilon) {
    const SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/occluder_walk.json");
    const Scene scene(d);
    const Walk w = walk(d, scene, 2, 16);
    if (w.frames.empty())
        GTEST_SKIP() << "no GL context";
    const PathDesc& path = d.paths.front();
    std::uint64_t fast = 0, culled = 0;
    for (int k = 0; k < 5; ++k) {
        const InterpFrame& f = w.frames[k];
        const Camera camera(cameraOnPath(path, d.camera, pathTime(path, k, 5)), 160, 120);
        const FrameResult base = renderBase(scene, camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, 0.1);
        EXPECT_EQ(v.violations, 0u) << "frame " << k << ", max ratio " << v.maxRatio;
        const std::uint64_t nFast = f.paths[size_t(PixelPath::Fast)];
        if (k == 0)
            EXPECT_EQ(nFast, 0u);
        else
            EXPECT_GT(nFast, 0u) << "frame " << k;
        EXPECT_TRUE(f.reprojection.available);
        EXPECT_EQ(f.ids.size(), k == 0 ? 0u : 160u * 120u);
        // Every fast pixel's object is the one the base eye ray sees first.
        for (int j = 0; j < 120; ++j)
            for (int i = 0; i < 160; ++i) {
                const PixelInfo& p = f.pixels[size_t(j) * 160 + i];
                if (p.path != PixelPath::Fast)
                    continue;
                const Ray ray = camera.eyeRay(i, j);
                Hit hit;
                ASSERT_TRUE(
                    scene.intersect(ray, WhittedTracer::rayEpsilon(ray.origin), kInfinity, &hit));
                ASSERT_EQ(hit.object, p.object) << "frame " << k << " pixel " << i << "," << j;
            }
        fast += nFast;
        culled += f.reprojection.culledCells;
    }
    EXPECT_GT(fast, 160u * 120u / 10);
    EXPECT_GT(culled, 0u);  // the hurdle hides floor cells of the last frame
}

// A checkered floor: a fast pixel has no traced hit, so it finds its (u,v) where its eye
// ray meets the floor's plane (TexturedSamples::uvAlong). The pixels on the check edges
// themselves take the fast path, each in its own check's colour.
TEST(ReprojRenderer, FastPixelsOnCheckEdgesStayWithinEpsilon) {
    SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/occluder_walk.json");
    d.textures["checks"] = contrastChecker();
    d.materials["floor"].texture = "checks";
    const Scene scene(d);
    std::string why;
    std::unique_ptr<IdRasterizer> rasterizer = createHeadlessIdRasterizer(&why);
    if (!rasterizer)
        GTEST_SKIP() << "no GL context: " << why;
    InterpOptions o = smallImageOptions();
    o.epsilon = 0.1;
    InterpRenderer renderer(scene, o);
    renderer.setIdRasterizer(std::move(rasterizer));
    const PathDesc& path = d.paths.front();
    const int w = 240, h = 180;
    std::uint64_t edges = 0, fastEdges = 0, floorPixels = 0, floorFast = 0;
    for (int k = 0; k < 4; ++k) {
        // Small steps, as in an interactive walk: most of the floor comes back fast.
        const Camera camera(cameraOnPath(path, d.camera, 0.02 * k), w, h);
        const InterpFrame f = renderer.render(camera, {});
        const FrameResult base = renderBase(scene, camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, 0.1);
        EXPECT_EQ(v.violations, 0u) << "frame " << k << ", max ratio " << v.maxRatio;
        if (k == 0)
            continue;
        const CheckEdgeCounts n = countCheckEdges(f, base.image, 0, PixelPath::Fast);
        floorPixels += n.pixels;
        floorFast += n.onPath;
        edges += n.edges;
        fastEdges += n.edgesOnPath;
    }
    ASSERT_GT(edges, 500u);
    EXPECT_GT(floorFast, floorPixels / 2);
    // Nearly as often fast as the rest of the floor (67% against 74%); looked up at the
    // interpolated (u,v), 9% of them were, against 40% of the floor.
    EXPECT_GT(double(fastEdges) / double(edges), 0.8 * double(floorFast) / double(floorPixels));
}

// A box hidden inside a wall's thickness lies in the shaft from the eye to the wall cells'
// back faces, but beyond every hit on the wall: it must not cull them (the shaft ends at
// the cells' hit plane, CullSection), and the frames stay within ε.
TEST(ReprojRenderer, AnObjectBeyondTheHitsCullsNothing) {
    const SceneDescription d = parseScene(R"({
      "format": "irt-scene", "version": 1,
      "camera": {"eye": [1.0, 1.5, 4.0], "target": [0.0, 1.5, -0.6], "up": [0, 1, 0], "fov_y_deg": 40},
      "settings": {"width": 160, "height": 120, "epsilon": 0.1, "max_depth": 2,
                   "background": [0.3, 0.4, 0.6], "ambient": [0.05, 0.05, 0.05]},
      "materials": {"plaster": {"diffuse": [0.7, 0.68, 0.62]}},
      "lights": [{"name": "lamp", "type": "point", "position": [1.0, 2.5, 3.0], "color": [0.9, 0.9, 0.85]}],
      "objects": [
        {"name": "wall", "material": "plaster", "type": "box", "min": [-4, 0, -1.0], "max": [4, 3, -0.6]},
        {"name": "inside", "material": "plaster", "type": "box", "min": [-2, 0.5, -0.95], "max": [2, 2.5, -0.65]}
      ],
      "paths": [{"name": "pan", "keyframes": [
        {"frame": 0, "eye": [1.0, 1.5, 4.0], "target": [0.0, 1.5, -0.6]},
        {"frame": 4, "eye": [0.8, 1.5, 4.0], "target": [-0.2, 1.5, -0.6]}]}]
    })",
                                          "inside_wall.json");
    const Scene scene(d);
    const PathDesc& path = d.paths.front();
    // Fast and all pixels of the wall in frames 2–5, with the shafts to the hit plane or, as
    // SPEC 5 is written, to the back face.
    auto wallPixels = [&](bool toHitPlane) -> std::pair<std::uint64_t, std::uint64_t> {
        const Walk w = walk(d, scene, 2, 16, true, toHitPlane);
        std::uint64_t fast = 0, wall = 0;
        for (size_t k = 0; k < w.frames.size(); ++k) {
            const InterpFrame& f = w.frames[k];
            const Camera camera(cameraOnPath(path, d.camera, pathTime(path, int(k), 5)), 160, 120);
            const FrameResult base = renderBase(scene, camera, {});
            const VerifyResult v = verifyFrame(f.frame.image, base.image, 0.1);
            EXPECT_EQ(v.violations, 0u) << "frame " << k << ", max ratio " << v.maxRatio;
            if (k == 0)
                continue;
            for (const PixelInfo& p : f.pixels) {
                wall += p.object == 0;
                fast += p.object == 0 && p.path == PixelPath::Fast;
            }
        }
        return {fast, wall};
    };
    const auto [fast, wall] = wallPixels(true);
    if (wall == 0)
        GTEST_SKIP() << "no GL context";
    EXPECT_GT(wall, 4u * 160u * 120u / 2);
    // Most of the wall's pixels come from the last frame's cells; with the back-face shaft,
    // which the hidden box meets, few do.
    EXPECT_GT(fast, wall / 2) << fast << " of " << wall;
    const auto [specFast, specWall] = wallPixels(false);
    EXPECT_EQ(specWall, wall);
    EXPECT_LT(specFast, wall / 4) << specFast << " of " << wall;
}

// The renderer trusts the id buffer no further than a pixel's own eye ray: with every
// polygon drawn 1.5 pixels too large, a pixel named by a clear piece of a blocked face, but
// whose ray crosses the back plane beside it (behind the hurdle), must take the usual paths.
TEST(ReprojRenderer, PixelsRoundedIntoAnIdPolygonStayWithinEpsilon) {
    const SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/occluder_walk.json");
    const Scene scene(d);
    const Walk w = walk(d, scene, 2, 16, true, true, true);
    const PathDesc& path = d.paths.front();
    std::uint64_t pieces = 0, fast = 0;
    for (int k = 0; k < 5; ++k) {
        const InterpFrame& f = w.frames[size_t(k)];
        const Camera camera(cameraOnPath(path, d.camera, pathTime(path, k, 5)), 160, 120);
        const FrameResult base = renderBase(scene, camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, 0.1);
        EXPECT_EQ(v.violations, 0u) << "frame " << k << ", max ratio " << v.maxRatio;
        pieces += f.reprojection.pieces;
        fast += f.paths[size_t(PixelPath::Fast)];
    }
    EXPECT_GT(pieces, 0u);  // clear pieces were drawn, next to blocked ones
    EXPECT_GT(fast, 0u);
}

/// A rasterizer that is broken, not rounded: its image has another size, or names a cell
/// it was not given.
class BrokenRasterizer final : public IdRasterizer {
public:
    explicit BrokenRasterizer(bool wrongSize) : wrongSize_(wrongSize) {}
    IdImage rasterize(int width, int height, std::span<const IdPolygon> polygons) override {
        IdImage ids(std::size_t(width) * std::size_t(height / (wrongSize_ ? 2 : 1)), 0u);
        ids[ids.size() / 2] = std::uint32_t(polygons.size()) + (wrongSize_ ? 0u : 7u);
        return ids;
    }
    std::string description() const override { return "broken"; }

private:
    bool wrongSize_;
};

TEST(ReprojRenderer, ABrokenIdBufferTurnsTheFastPathOffWithAReason) {
    // The span fill indexed the id image by row and the cell table by id without a check
    // (found by review): a short image or a stray id was read out of bounds.
    const SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/occluder_walk.json");
    const Scene scene(d);
    const PathDesc& path = d.paths.front();
    for (const bool wrongSize : {true, false}) {
        InterpOptions o = smallImageOptions();
        o.epsilon = 0.1;
        InterpRenderer renderer(scene, o);
        renderer.setIdRasterizer(std::make_unique<BrokenRasterizer>(wrongSize));
        for (int k = 0; k < 3; ++k) {
            const Camera camera(cameraOnPath(path, d.camera, pathTime(path, k, 5)), 160, 120);
            const InterpFrame f = renderer.render(camera, {});
            EXPECT_EQ(f.paths[size_t(PixelPath::Fast)], 0u);
            EXPECT_TRUE(f.ids.empty());
            if (k == 1) {  // the first frame with cells to reproject
                EXPECT_NE(f.reprojection.failure.find(wrongSize ? "came back with 9600 pixels "
                                                                  "for 19200"
                                                                : "it named cell"),
                          std::string::npos)
                    << f.reprojection.failure;
            }
            const FrameResult base = renderBase(scene, camera, {});
            EXPECT_EQ(verifyFrame(f.frame.image, base.image, 0.1).violations, 0u);
        }
    }
}

TEST(ReprojRenderer, SameFramesForAnyThreadCount) {
    const SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/occluder_walk.json");
    const Scene scene(d);
    const Walk a = walk(d, scene, 1, 16), b = walk(d, scene, 2, 7);
    if (a.frames.empty())
        GTEST_SKIP() << "no GL context";
    for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(a.frames[k].frame.image.pixels(), b.frames[k].frame.image.pixels()) << k;
        EXPECT_EQ(a.frames[k].paths, b.frames[k].paths) << k;
        EXPECT_EQ(a.frames[k].ids, b.frames[k].ids) << k;
    }
}

TEST(ReprojRenderer, SpecOnlyModeReprojectsEyesOutsideTheFrontFaceOnly) {
    const SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/occluder_walk.json");
    const Scene scene(d);
    const Walk spec = walk(d, scene, 2, 16, false), wide = walk(d, scene, 2, 16, true);
    if (spec.frames.empty())
        GTEST_SKIP() << "no GL context";
    std::uint64_t fastSpec = 0, fastWide = 0;
    for (int k = 1; k < 5; ++k) {
        fastSpec += spec.frames[k].paths[size_t(PixelPath::Fast)];
        fastWide += wide.frames[k].paths[size_t(PixelPath::Fast)];
        EXPECT_EQ(spec.frames[k].reprojection.behindCulled, 0u);
    }
    // The floor's dominant face pair (−z) has the eye between its planes.
    EXPECT_GT(fastWide, fastSpec);
}

}  // namespace
}  // namespace irt
