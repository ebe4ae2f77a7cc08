// SPDX-License-Identifier: MIT
// The interpolant renderer: the error bound holds (zero violations against base), the
// image is the same for any thread count, interpolants are actually used where radiance is
// smooth, the cost model's footprint matches the pixels whose eye rays lie in a cell, and
// the verify metric counts what SPEC 9 says.
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "interp/cell_footprint.h"
#include "interp/interp_renderer.h"
#include "interp/interp_stats.h"
#include "interp/verify.h"
#include "interp_test_util.h"
#include "linetree/face_pair.h"
#include "render/camera_path.h"
#include "scene/load.h"

namespace irt {
namespace {

SceneDescription litFloorWithSphere() {
    SceneDescription d;
    MaterialDesc floor;
    floor.diffuse = Color(0.6, 0.55, 0.5);
    floor.specular = Color(0.2);
    floor.roughness = 0.3;
    d.materials["floor"] = floor;
    MaterialDesc shiny;
    shiny.diffuse = Color(0.5, 0.1, 0.1);
    shiny.specular = Color(0.4);
    shiny.roughness = 0.15;
    d.materials["shiny"] = shiny;
    ObjectDesc plane;
    plane.material = "floor";
    plane.shape = PolygonDesc{{{-10, 0, -10}, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}}};
    d.objects.push_back(plane);
    ObjectDesc ball;
    ball.material = "shiny";
    ball.shape = SphereDesc{{0, 1, 0}, 1.0};
    d.objects.push_back(ball);
    LightDesc lamp;
    lamp.name = "lamp";
    lamp.position = {2, 4, 3};
    lamp.color = Color(0.8);
    d.lights.push_back(lamp);
    LightDesc sun;
    sun.name = "sun";
    sun.type = LightDesc::Type::Directional;
    sun.direction = {-0.3, -1, -0.2};
    sun.color = Color(0.3);
    d.lights.push_back(sun);
    d.settings.ambient = Color(0.05);
    d.camera.eye = {0, 3, 8};
    d.camera.target = {0, 0.5, 0};
    return d;
}

TEST(Interp, ZeroViolationsAndInterpolatesSmoothRegions) {
    const SceneDescription d = litFloorWithSphere();
    const Scene scene(d);
    const Camera camera(d.camera, 200, 150);
    const FrameResult base = renderBase(scene, camera, {});
    for (double eps : {0.05, 0.1, 0.2, 0.5}) {
        InterpOptions o = smallImageOptions();
        o.epsilon = eps;
        InterpRenderer r(scene, o);
        const InterpFrame f = r.render(camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, eps);
        EXPECT_EQ(v.violations, 0u) << "epsilon " << eps << ", max ratio " << v.maxRatio;
        EXPECT_LE(v.maxRatio, 1.0);
        // The floor is smooth and lit: a good part of the image must be interpolated.
        EXPECT_GT(f.paths[size_t(PixelPath::Interpolate)], 200u * 150u / 10) << eps;
        const std::uint64_t all = f.paths[0] + f.paths[1] + f.paths[2];
        EXPECT_EQ(all, 200u * 150u);
    }
}

TEST(Interp, AnObjectWithEmptyBoundsRendersAndVerifies) {
    // An intersection whose parts' boxes are apart is empty: base renders it (as nothing);
    // the interpolant renderer threw building its face pairs. Found by an adversarial hunt.
    const SceneDescription d = parseScene(R"({"format": "irt-scene", "version": 1,
      "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 45},
      "materials": {"m": {"diffuse": [0.8, 0.8, 0.8]}},
      "lights": [{"name": "l", "type": "point", "position": [2, 3, 4], "color": [1, 1, 1]}],
      "objects": [
        {"type": "sphere", "center": [0, -1, 0], "radius": 0.5, "material": "m"},
        {"type": "intersection", "material": "m", "children": [
          {"type": "sphere", "center": [-2, 0, 0], "radius": 0.5},
          {"type": "sphere", "center": [2, 0, 0], "radius": 0.5}]}]})",
                                          "empty_intersection.json");
    const Scene scene(d);
    ASSERT_TRUE(scene.objects()[1].bounds().isEmpty());
    const Camera camera(d.camera, 64, 48);
    const FrameResult base = renderBase(scene, camera, {});
    InterpRenderer r(scene, smallImageOptions());
    const InterpFrame f = r.render(camera, {});
    const VerifyResult v = verifyFrame(f.frame.image, base.image, r.options().epsilon);
    EXPECT_EQ(v.violations, 0u) << v.maxRatio;
}

TEST(Interp, ARayTreeTooLargeToRecordIsTracedNotKept) {
    // A sphere and a box that both reflect and refract all light double the ray tree at
    // every level: at depth 34 a sample's tree grew without bound, and the renderer with
    // it, until the system killed it at depth 64 (fuzzing found it). A tree past
    // kMaxRecordedNodes is traced in full but not recorded, so it gives no interpolant.
    const SceneDescription d = parseScene(R"({"format": "irt-scene", "version": 1,
      "camera": {"eye": [0, 1.5, 5], "target": [0, 0.5, 0], "fov_y_deg": 45},
      "settings": {"max_depth": 34},
      "materials": {"rt": {"diffuse": [0.1, 0.1, 0.1], "reflect": [1, 1, 1],
                           "transmit": [1, 1, 1], "ior": 1.5}, "fl": {}},
      "lights": [{"name": "k", "type": "point", "position": [3, 5, 4], "color": [1, 1, 1]}],
      "objects": [
        {"type": "polygon", "material": "fl",
         "vertices": [[-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4]]},
        {"type": "sphere", "material": "rt", "center": [0, 1, 0], "radius": 1},
        {"type": "box", "material": "rt", "min": [1.2, 0, -1], "max": [2, 2, 1]}]})",
                                          "deep_tree.json");
    const Scene scene(d);
    const Camera camera(d.camera, 48, 36);
    const FrameResult base = renderBase(scene, camera, {});
    InterpOptions o = smallImageOptions();
    o.minPixels = 4;
    InterpRenderer r(scene, o);
    const InterpFrame f = r.render(camera, {});
    const VerifyResult v = verifyFrame(f.frame.image, base.image, r.options().epsilon);
    EXPECT_EQ(v.violations, 0u) << v.maxRatio;
    EXPECT_GT(f.details.count("ray tree too large to record")
                  ? f.details.at("ray tree too large to record")
                  : 0u,
              0u);
    EXPECT_GT(f.paths[size_t(PixelPath::Interpolate)], 0u);  // the floor away from them
    // Unbounded, the trees took 12 MB here (110 000 of them).
    EXPECT_LT(r.memory().rayTrees.live, std::size_t(4) << 20);
}

TEST(Interp, AFrameWhoseCancelCutTreesShortKeepsNothingOfThem) {
    // Glass in glass around the eye, down to max_depth 40 (render_test.cpp's scene), and a
    // floor inside the inner sphere whose pixels build interpolants while the glass pixels
    // run (the first tiles, whose thread stays in them). The frame comes back once
    // cancelled, and a result its cut trees gave is not base's, so nothing of it is kept.
    SceneDescription d = loadScene(IRT_SOURCE_DIR "/tests/data/good_scenes/nested_glass_deep.json");
    ObjectDesc floor;
    floor.name = "floor";
    floor.material = "matte";
    floor.shape = PolygonDesc{
        {{-0.65, -0.3, -0.65}, {-0.65, -0.3, 0.65}, {0.65, -0.3, 0.65}, {0.65, -0.3, -0.65}}};
    d.materials["matte"] = MaterialDesc{};
    d.objects.push_back(floor);
    d.camera.target = Vec3(0, -0.7, -1);  // the floor in the lower two thirds, glass above
    const Scene scene(d);
    const Camera camera(d.camera, 32, 24);
    InterpOptions o = smallImageOptions();
    o.minPixels = 4;
    o.reusePixels = true;
    InterpRenderer r(scene, o);
    // Cancelled once two tiles are done, which are the floor's (a glass tile never ends): a
    // fixed wait was too short under ThreadSanitizer for any floor tile to finish.
    struct TilesDone : RenderObserver {
        std::atomic<int> done{0};
        void onProgress(double) override { done.fetch_add(1); }
    } tiles;
    CancelToken cancel;
    std::thread stopper([&] {
        for (int k = 0; k < 3000 && tiles.done.load() < 2; ++k)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        cancel.cancel();
    });
    RenderOptions two;
    two.threads = 2;
    two.tileSize = 4;
    const InterpFrame f = r.render(camera, two, &tiles, &cancel);
    stopper.join();
    EXPECT_TRUE(f.frame.cancelled);
    // The glass tiles never end, so the cancel found a tree at least kCancelPollDepth deep.
    EXPECT_TRUE(f.treesCutShort);
    // The floor's pixels built interpolants (invalid ones: the spheres' boxes lie in every
    // shadow shaft), so the cache held them until the end of the frame. Under
    // ThreadSanitizer the first tiles done held only cells too small to build: such a run
    // cannot show them dropped.
    if (r.totals().interpolantsBuilt == 0)
        GTEST_SKIP() << "no floor tile built an interpolant before the cancel";
    EXPECT_EQ(r.census().payloads, 0u);
    EXPECT_EQ(r.memory().samples.live, InterpRenderer(scene, o).memory().samples.live);
}

TEST(Interp, ARadianceBeyondAFloatIsStoredAsTheLargestFloat) {
    // Every colour at the format's limit of 1e15: a light, a diffuse colour and a texture
    // make 1e45, past a float. Both renderers wrote infinities at exit 0, and verify then
    // counted every such pixel over the bound (fuzzing found it).
    const SceneDescription d = parseScene(R"({"format": "irt-scene", "version": 1,
      "camera": {"eye": [0, 2, 4], "target": [0, 0, 0], "fov_y_deg": 45},
      "textures": {"hot": {"checker": {"colors": [[1e15, 1e15, 1e15], [1e15, 1e15, 1e15]]}}},
      "materials": {"m": {"diffuse": [1e15, 1e15, 1e15], "texture": "hot"}},
      "lights": [{"name": "l", "type": "point", "position": [1, 3, 2], "color": [1e15, 1e15, 1e15]}],
      "objects": [{"type": "polygon", "material": "m",
                   "vertices": [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]]}]})",
                                          "hot.json");
    const Scene scene(d);
    const Camera camera(d.camera, 32, 24);
    const FrameResult base = renderBase(scene, camera, {});
    InterpRenderer r(scene, smallImageOptions());
    const InterpFrame f = r.render(camera, {});
    std::size_t largest = 0;
    for (const Image* image : {&base.image, &f.frame.image})
        for (const glm::vec3& p : image->pixels()) {
            for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(p[k]));
            largest += p.x == std::numeric_limits<float>::max() ? 1 : 0;
        }
    EXPECT_GT(largest, 0u);
    const VerifyResult v = verifyFrame(f.frame.image, base.image, r.options().epsilon);
    EXPECT_EQ(v.violations, 0u) << v.maxRatio;
}

TEST(Interp, SameImageForAnyThreadCount) {
    const SceneDescription d = litFloorWithSphere();
    const Scene scene(d);
    const Camera camera(d.camera, 120, 90);
    RenderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    two.tileSize = 5;
    InterpRenderer a(scene, smallImageOptions()), b(scene, smallImageOptions());
    const InterpFrame fa = a.render(camera, one), fb = b.render(camera, two);
    EXPECT_EQ(fa.frame.image.pixels(), fb.frame.image.pixels());
    EXPECT_EQ(fa.paths, fb.paths);
    // Each tile's walks start where its last ones ended (WalkHints): other tiles, other
    // starts, the same cells and reasons.
    EXPECT_EQ(fa.reasons, fb.reasons);
    EXPECT_EQ(a.totals().interpolantsBuilt, b.totals().interpolantsBuilt);
    // Unique rays (SPEC 6): neighbouring cells share corners, so fewer rays are traced than
    // corners asked for, and each corner is traced once whatever the thread count.
    const InterpTotals ta = a.totals(), tb = b.totals();
    EXPECT_GT(ta.samplesTraced, 0u);
    EXPECT_LT(ta.samplesTraced, ta.sampleLookups);
    EXPECT_EQ(ta.samplesTraced, tb.samplesTraced);
    EXPECT_EQ(ta.sampleLookups, tb.sampleLookups);
}

TEST(Interp, WalksThatStartAtAHintEndWhereTheRootsWalksEnd) {
    // One-pixel tiles: every walk starts at the root (WalkHints live per tile). Against
    // 16-pixel tiles, where most walks start at the cell the last one ended in, the pixels'
    // paths, reasons, objects, bounds and radiance must all agree, frame after frame.
    const SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/museum.json");
    const Scene scene(d);
    RenderOptions single, tiles;
    single.tileSize = 1;
    single.threads = tiles.threads = 1;
    InterpRenderer a(scene, smallImageOptions()), b(scene, smallImageOptions());
    const PathDesc& path = d.paths.front();
    for (int k = 0; k < 3; ++k) {
        const Camera camera(cameraOnPath(path, d.camera, pathTime(path, k, 3)), 96, 72);
        const InterpFrame fa = a.render(camera, single), fb = b.render(camera, tiles);
        EXPECT_EQ(fa.hintedWalks, 0u) << k;
        // Most walks of a tile start at a hint (the frame's slow and interpolated pixels).
        EXPECT_GT(
            fb.hintedWalks,
            (fb.paths[size_t(PixelPath::Interpolate)] + fb.paths[size_t(PixelPath::Slow)]) / 2)
            << k;
        ASSERT_EQ(fa.frame.image.pixels(), fb.frame.image.pixels()) << "frame " << k;
        EXPECT_EQ(fa.paths, fb.paths) << k;
        EXPECT_EQ(fa.reasons, fb.reasons) << k;
        for (size_t p = 0; p < fa.pixels.size(); ++p) {
            const PixelInfo &x = fa.pixels[p], &y = fb.pixels[p];
            EXPECT_TRUE(x.path == y.path && x.reason == y.reason && x.detail == y.detail &&
                        x.object == y.object && x.bound == y.bound)
                << "frame " << k << ", pixel " << p;
        }
    }
    EXPECT_EQ(a.totals().interpolantsBuilt, b.totals().interpolantsBuilt);
}

TEST(Interp, UnsafeModeSkipsOnlyTheNonlinearityTest) {
    // Without the ε test more pixels interpolate (the demonstration of SPEC 4.2); cells whose
    // radiance cannot be bounded at all (grazing, terminator) still fail for nonlinearity.
    const SceneDescription d = litFloorWithSphere();
    const Scene scene(d);
    const Camera camera(d.camera, 120, 90);
    InterpOptions safe = smallImageOptions(), unsafe = smallImageOptions();
    unsafe.unsafeSkipNonlinearity = true;
    InterpRenderer a(scene, safe), b(scene, unsafe);
    const InterpFrame fa = a.render(camera, {}), fb = b.render(camera, {});
    EXPECT_GT(fb.paths[size_t(PixelPath::Interpolate)], fa.paths[size_t(PixelPath::Interpolate)]);
    EXPECT_LT(fb.reasons[size_t(SlowReason::Nonlinearity)],
              fa.reasons[size_t(SlowReason::Nonlinearity)]);
}

TEST(Interpolant, AtIsQuadrilinearInTheCell) {
    // A multilinear function is its own quadrilinear interpolant: at() of its 16 corner
    // values gives it back anywhere in the cell, the corners exactly, and outside the cell
    // the value at the nearest point of it.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int trial = 0; trial < 200; ++trial) {
        RayCoords lo, hi;
        for (int i = 0; i < 4; ++i) {
            lo[i] = u(rng);
            hi[i] = lo[i] + 0.01 + std::abs(u(rng));
        }
        std::array<double, 16> coef;
        for (double& c : coef) c = u(rng);
        // f = Σ_S coef[S]·Π_{i in S} t_i over the 16 subsets S of the axes.
        auto f = [&](const std::array<double, 4>& t) {
            double sum = 0.0;
            for (int s = 0; s < 16; ++s) {
                double term = coef[s];
                for (int i = 0; i < 4; ++i)
                    if (s >> i & 1)
                        term *= t[i];
                sum += term;
            }
            return sum;
        };
        Interpolant in;
        for (int k = 0; k < 16; ++k) {
            const std::array<double, 4> t{double(k & 1), double(k >> 1 & 1), double(k >> 2 & 1),
                                          double(k >> 3 & 1)};
            in.radiance[k] = Color(f(t), 2.0 * f(t), -f(t));
        }
        for (int k = 0; k < 16; ++k) {
            RayCoords x;
            for (int i = 0; i < 4; ++i) x[i] = k >> i & 1 ? hi[i] : lo[i];
            ASSERT_EQ(in.at(lo, hi, x, Vec2(0.0)), in.radiance[k]) << trial << " corner " << k;
        }
        std::array<double, 4> t;
        RayCoords x;
        for (int i = 0; i < 4; ++i) {
            t[i] = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
            x[i] = lo[i] + t[i] * (hi[i] - lo[i]);
        }
        const Color c = in.at(lo, hi, x, Vec2(0.0));
        EXPECT_NEAR(c.x, f(t), 1e-12) << trial;
        EXPECT_NEAR(c.y, 2.0 * f(t), 1e-12) << trial;
        // Past the upper end of axis 2: the value on that face.
        RayCoords beyond = x;
        beyond[2] = hi[2] + 1.0;
        std::array<double, 4> onFace = t;
        onFace[2] = 1.0;
        EXPECT_NEAR(in.at(lo, hi, beyond, Vec2(0.0)).z, -f(onFace), 1e-12) << trial;
    }
}

TEST(CellFootprint, MatchesThePixelsWhoseEyeRaysLieInTheCell) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    const Bounds3 box({-1, 0, -1}, {1, 0.5, 1});
    const auto pairs = makeFacePairs(box, 1e-3);
    int checked = 0;
    for (int trial = 0; trial < 40; ++trial) {
        CameraDesc cd;
        cd.eye = {6 * u(rng) - 3, 2 + 3 * u(rng), 6 * u(rng) - 3};
        cd.target = {0.4 * u(rng), 0.2, 0.4 * u(rng)};
        const Camera cam(cd, 64, 48);
        for (const FacePair& fp : pairs) {
            if (!eyeBeforeBack(fp, cd.eye))
                continue;
            RayCoords lo, hi;
            for (int i = 0; i < 4; ++i) {
                const double a = fp.lo[i] + (fp.hi[i] - fp.lo[i]) * u(rng);
                const double b = fp.lo[i] + (fp.hi[i] - fp.lo[i]) * u(rng);
                lo[i] = std::min(a, b);
                hi[i] = std::max(a, b);
            }
            int inside = 0;
            for (int j = 0; j < 48; ++j)
                for (int i = 0; i < 64; ++i) {
                    // Every eye ray that travels along the pair's direction and whose line
                    // lies in the cell, whatever its dominant axis.
                    const Ray r = cam.eyeRay(i, j);
                    if (fp.sign * r.dir[fp.axis] <= 0)
                        continue;
                    const RayCoords x = toCoords(fp, r);
                    bool in = true;
                    for (int k = 0; k < 4; ++k) in = in && x[k] >= lo[k] && x[k] <= hi[k];
                    inside += in;
                }
            const double area = footprintPixels(fp, lo, hi, cam);
            if (!std::isfinite(area))
                continue;
            // Pixel centres sample the area: agree up to the pixels along its boundary.
            const double perimeterPixels = 4.0 * std::sqrt(std::max(area, 1.0)) + 4.0;
            EXPECT_NEAR(double(inside), area, perimeterPixels)
                << "face pair " << fp.index << " trial " << trial;
            ++checked;
        }
    }
    EXPECT_GT(checked, 40);
}

TEST(Verify, CountsChannelsOverTheRelativeBound) {
    Image base(2, 1), interp(2, 1);
    base.at(0, 0) = {1.0f, 0.5f, 0.0f};
    base.at(1, 0) = {0.2f, 0.2f, 0.2f};
    interp.at(0, 0) = {1.09f, 0.5f, 0.0039f};  // within 0.1·1; exact; 0.0039 > 0.1·τ
    interp.at(1, 0) = {0.2f, 0.23f, 0.2f};     // 0.03 > 0.1·0.2
    const VerifyResult v = verifyFrame(interp, base, 0.1);
    EXPECT_EQ(v.violations, 2u);
    EXPECT_EQ(v.violatingPixels, 2u);
    EXPECT_NEAR(v.maxRatio, 0.0039 / (0.1 / 255.0), 1e-3);
    const VerifyResult same = verifyFrame(base, base, 0.1);
    EXPECT_EQ(same.violations, 0u);
    EXPECT_TRUE(std::isinf(same.psnr));
    // A difference above the display's white still counts: PSNR is not inf then.
    Image bright(1, 1), brighter(1, 1);
    bright.at(0, 0) = {2.0f, 2.0f, 2.0f};
    brighter.at(0, 0) = {2.002f, 2.0f, 2.0f};
    const VerifyResult hdr = verifyFrame(brighter, bright, 0.1);
    EXPECT_EQ(hdr.violations, 0u);
    EXPECT_TRUE(std::isfinite(hdr.psnr));
    EXPECT_NEAR(hdr.psnr, 10.0 * std::log10(3.0 / (0.002 * 0.002)), 0.01);
    // A NaN is never within the bound (found by review: every comparison with it was false,
    // so it passed with 0 violations and a PSNR of inf, as if identical).
    Image nan(1, 1);
    nan.at(0, 0) = {0.5f, std::numeric_limits<float>::quiet_NaN(), 0.5f};
    Image half(1, 1);
    half.at(0, 0) = {0.5f, 0.5f, 0.5f};
    for (const VerifyResult& n : {verifyFrame(nan, half, 0.1), verifyFrame(half, nan, 0.1)}) {
        EXPECT_EQ(n.violations, 1u);
        EXPECT_EQ(n.violatingPixels, 1u);
        EXPECT_TRUE(std::isinf(n.maxRatio));
        EXPECT_TRUE(std::isnan(n.psnr));
    }
}

TEST(Verify, TheStatsWriteWhatJsonHasNoNumberForAsAWord) {
    // nlohmann writes an infinite or NaN double as null: a NaN pixel's ratio was null, and
    // a PSNR of -inf (an infinite pixel) was written "inf", which means identical images.
    Image half(1, 1), inf(1, 1), nan(1, 1);
    half.at(0, 0) = {0.5f, 0.5f, 0.5f};
    inf.at(0, 0) = {0.5f, std::numeric_limits<float>::infinity(), 0.5f};
    nan.at(0, 0) = {0.5f, std::numeric_limits<float>::quiet_NaN(), 0.5f};
    const nlohmann::json same = verifyJson(verifyFrame(half, half, 0.1), 1.0);
    EXPECT_EQ(same["psnr"], "inf");
    EXPECT_EQ(same["max_ratio"], 0.0);
    const nlohmann::json infinite = verifyJson(verifyFrame(inf, half, 0.1), 1.0);
    EXPECT_EQ(infinite["psnr"], "-inf");
    EXPECT_EQ(infinite["max_ratio"], "inf");
    const VerifyResult n = verifyFrame(nan, half, 0.1);
    const nlohmann::json notANumber = verifyJson(n, 1.0);
    EXPECT_EQ(notANumber["psnr"], "nan");
    EXPECT_EQ(notANumber["max_ratio"], "inf");
    EXPECT_EQ(verifyTotalsJson(n, 2.0)["max_ratio"], "inf");
    EXPECT_EQ(verifyTotalsJson(n, 2.0)["base_wall_ms_total"], 2.0);
}

TEST(Verify, TheBoundLeavesRoomForTheImagesRounding) {
    // An interpolant whose error is as large as its bound allows (boundEpsilon), rounded to
    // the float images, still meets ε. A reserve of ε·10^-4 alone was short below
    // ε ≈ 1.2e-3 (found by review): at ε = 1e-6 most of these pixels failed.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> radiance(0.0, 4.0), sign(-1.0, 1.0);
    for (double epsilon : {1e-7, 1e-6, 1e-5, 1e-3, 1.1e-3, 0.1, 1.0, 10.0}) {
        const double allowed = boundEpsilon(epsilon);
        Image base(512, 512), interp(512, 512);
        for (size_t p = 0; p < base.pixels().size(); ++p)
            for (int k = 0; k < 3; ++k) {
                // Near τ and powers of two, where a float's rounding is largest relatively.
                const double l = p % 4 == 0   ? kTau * (1.0 + sign(rng) * 1e-6)
                                 : p % 4 == 1 ? std::ldexp(1.0, int(p % 9) - 4) * 1.0000001
                                              : radiance(rng);
                const double off =
                    std::copysign(std::max(allowed, 0.0) * std::max(l, kTau), sign(rng));
                base.pixels()[p][k] = float(l);
                interp.pixels()[p][k] = float(std::max(0.0, l + off));
            }
        EXPECT_EQ(verifyFrame(interp, base, epsilon).violations, 0u) << "epsilon " << epsilon;
    }
    EXPECT_LE(boundEpsilon(2e-7), 0.0);  // below the floats' resolution nothing is valid
}

}  // namespace
}  // namespace irt
