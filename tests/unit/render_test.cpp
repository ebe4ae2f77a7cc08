// SPDX-License-Identifier: MIT
// The base ray tracer on scenes with known answers (after pbrt-v4's analytic integrator
// tests): mean radiance of a diffuse sphere, shadows, mirrors, refraction and total
// internal reflection, maximum depth, and thread-count independence.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <thread>
#include <utility>
#include <variant>

#include <gtest/gtest.h>

#include "render/renderer.h"
#include "render/shading.h"
#include "render/whitted.h"
#include "scene/load.h"
#include "util/error.h"

namespace irt {
namespace {
namespace fs = std::filesystem;

ObjectDesc object(ShapeDesc shape, const std::string& material) {
    ObjectDesc o;
    o.shape = std::move(shape);
    o.material = material;
    return o;
}

MaterialDesc diffuse(Color c) {
    MaterialDesc m;
    m.diffuse = c;
    return m;
}

LightDesc directional(Vec3 direction, Color color = Color(1.0)) {
    LightDesc l;
    l.name = "sun";
    l.type = LightDesc::Type::Directional;
    l.direction = direction;
    l.color = color;
    return l;
}

LightDesc point(Vec3 position, Color color = Color(1.0)) {
    LightDesc l;
    l.name = "lamp" + std::to_string(int(position.x * 100 + position.y * 10));
    l.type = LightDesc::Type::Point;
    l.position = position;
    l.color = color;
    return l;
}

TEST(BaseTracer, DiffuseSphereHasAnalyticMeanRadiance) {
    // A unit sphere, ρ_d = 0.5, lit along the view direction and seen from far away: the
    // mean of ρ_d·(N·L) over the projected disk is ρ_d · 2/3.
    SceneDescription d;
    d.materials["m"] = diffuse(Color(0.5));
    d.objects.push_back(object(SphereDesc{{0, 0, 0}, 1.0}, "m"));
    d.lights.push_back(directional({0, 0, -1}));
    d.camera.eye = {0, 0, 1000};
    d.camera.target = {0, 0, 0};
    d.camera.fovYDeg = 2 * std::atan(1.2 / 1000) * 180 / M_PI;
    const Scene scene(d);
    const Camera camera(d.camera, 401, 401);
    const FrameResult frame = renderBase(scene, camera, {});
    double sum = 0;
    int covered = 0;
    for (int j = 0; j < 401; ++j)
        for (int i = 0; i < 401; ++i) {
            Hit hit;
            if (!scene.intersect(camera.eyeRay(i, j), 0, kInfinity, &hit)) {
                EXPECT_EQ(frame.image.at(i, j), glm::vec3(0.0f));
                continue;
            }
            sum += frame.image.at(i, j).x;
            ++covered;
        }
    // The disk covers π/(2.4²) of the image.
    EXPECT_NEAR(covered / (401.0 * 401.0), M_PI / (2.4 * 2.4), 0.005);
    EXPECT_NEAR(sum / covered, 0.5 * 2.0 / 3.0, 0.002);
    EXPECT_EQ(frame.rays.eye, 401u * 401u);
    EXPECT_EQ(frame.rays.shadow, std::uint64_t(covered));
    EXPECT_EQ(frame.rays.secondary, 0u);
}

SceneDescription floorWithBlocker() {
    SceneDescription d;
    d.settings.ambient = Color(0.1);
    d.materials["floor"] = diffuse(Color(0.6));
    d.objects.push_back(object(BoxDesc{{-10, -1, -10}, {10, 0, 10}}, "floor"));
    d.objects.push_back(object(BoxDesc{{-1, 2, -1}, {1, 2.2, 1}}, "floor"));
    d.lights.push_back(directional({0, -1, 0}));
    return d;
}

// In shadows.json the table top and the cap of its leg are coplanar (y = 0.8): an eye ray
// to the cap hits both at exactly the same t. The lower object index takes it, in the
// scene as loaded and after the floor moved, which rebuilds the BVH and changes the order
// it visits the two in. (The first one found used to win, so the two scenes disagreed on
// some of these rays, and the pixel cache then kept the other one's colour: EditRandom.)
TEST(BaseTracer, CoplanarSurfacesHitTheSameObjectWhateverTheBvh) {
    SceneDescription d = loadScene(IRT_SOURCE_DIR "/scenes/shadows.json");
    const Scene loaded(d);
    TransformDesc shift;  // the floor's, as the random edit made it
    shift.translate = {-0.37821571782118363, -0.347472424349622, 0.5171381192576295};
    d.objects[0].transform = shift;
    const Scene moved(d);
    const Vec3 eye(-0.1436405869495601, 3.1289070698941037, 6.419609535309926);
    for (int k = 0; k < 64; ++k) {
        const double a = 0.1 * k, r = 0.035 * (k % 8) / 7.0;  // on the cap (radius 0.04)
        const Vec3 target(-2.0 + r * std::cos(a), 0.8, -1.0 + r * std::sin(a));
        const Ray ray{eye, glm::normalize(target - eye)};
        Hit h0, h1;
        ASSERT_TRUE(loaded.intersect(ray, 1e-6, kInfinity, &h0));
        ASSERT_TRUE(moved.intersect(ray, 1e-6, kInfinity, &h1));
        EXPECT_EQ(h0.object, h1.object) << "ray " << k;
        EXPECT_LE(h0.object, 31) << "ray " << k;  // the top (30) or the leg (31)
    }
}

// The first hit of every object tried in double precision, ties to the lower index: what
// Scene::intersect must return whatever its BVH.
std::optional<std::pair<int, double>> bruteForceHit(const Scene& scene, const Ray& ray,
                                                    double tmin) {
    std::optional<std::pair<int, double>> best;
    for (size_t k = 0; k < scene.objects().size(); ++k) {
        const SceneObject& o = scene.objects()[k];
        SurfaceHit h;
        const double limit = best ? best->second : kInfinity;
        if (std::visit([&](const auto& g) { return g.intersect(ray, tmin, limit, &h); },
                       o.geometry))
            best = {int(k), h.t};
    }
    return best;
}

/// Fires 20000 rays from eyes `distance` away at points within 10^-2 of an edge of the
/// first two objects (boxes) and counts those where Scene::intersect or Scene::occluder
/// disagrees with bruteForceHit; reports the first few. *hits: rays that hit something.
int edgeRaysBaseGetsWrong(const Scene& scene, double distance, int* hits) {
    std::mt19937_64 rng(20261215);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int wrong = 0;
    *hits = 0;
    for (int k = 0; k < 20000; ++k) {
        // A point on a box's face within 10^-2 of one of the face's edges.
        const Bounds3 b = scene.objects()[k % 2].bounds();
        Vec3 target;
        for (int a = 0; a < 3; ++a)
            target[a] = b.lo[a] + (0.5 + 0.5 * u(rng)) * (b.hi[a] - b.lo[a]);
        const int faceAxis = k % 3;
        const int edgeAxis = (faceAxis + 1 + (k / 3) % 2) % 3;
        target[faceAxis] = u(rng) < 0 ? b.lo[faceAxis] : b.hi[faceAxis];
        target[edgeAxis] = u(rng) < 0 ? b.hi[edgeAxis] - 5e-3 * (1 + u(rng))
                                      : b.lo[edgeAxis] + 5e-3 * (1 + u(rng));
        Vec3 dir(u(rng), u(rng), u(rng));
        if (glm::length(dir) < 0.1)
            continue;
        dir = glm::normalize(dir);
        const Vec3 eye = target - distance * (1.0 + 0.37 * u(rng)) * dir;
        const Ray ray{eye, glm::normalize(target - eye)};
        const double tmin = 1e-6;
        const auto want = bruteForceHit(scene, ray, tmin);
        Hit hit;
        const bool got = scene.intersect(ray, tmin, kInfinity, &hit);
        // Shadow rays too: the segment to just beyond the target.
        const double tmax = glm::length(target - eye) + 1.0;
        const bool blocked = scene.occluder(ray, tmin, tmax) >= 0;
        *hits += want.has_value();
        if (got != want.has_value() || (got && hit.object != want->first) ||
            blocked != (want && want->second < tmax)) {
            if (++wrong <= 5)
                ADD_FAILURE() << "ray " << k << ": base hits " << (got ? hit.object : -1)
                              << (blocked ? ", blocked" : ", clear") << "; in double "
                              << (want ? want->first : -1);
        }
    }
    return wrong;
}

SceneDescription twoBoxesAndABall() {
    SceneDescription d;
    d.materials["m"] = diffuse(Color(0.5));
    d.objects.push_back(object(BoxDesc{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}}, "m"));
    d.objects.push_back(object(BoxDesc{{1.0, -0.3, -0.2}, {1.7, 0.4, 0.3}}, "m"));
    d.objects.push_back(object(SphereDesc{{-1.5, 0.2, 0.4}, 0.6}, "m"));
    return d;
}

// Embree traverses with the ray rounded to floats. From an eye 10^5 away from unit boxes
// that ray lies up to 4·10^-3 off the double one, far more than the boxes were padded by
// (float steps at their own magnitude): rays that graze a box's edge were culled, so base
// missed surfaces that the double ray hits, and which ones depended on the BVH. The float
// ray now starts where the double one meets the objects' box. 663 of these rays were wrong.
TEST(BaseTracer, AnEyeFarBeyondTheObjectsMissesNoHitNearTheirEdges) {
    const Scene scene(twoBoxesAndABall());
    int hits = 0;
    EXPECT_EQ(edgeRaysBaseGetsWrong(scene, 1e5, &hits), 0);
    EXPECT_GT(hits, 10000);
}

// The same boxes in a scene that reaches 3·10^4 from the origin: rays start anywhere in
// it, so every box is padded for float steps at the scene's largest coordinate, not only
// at its own (23 of these rays were wrong with the shift alone, 176 before either).
TEST(BaseTracer, AnEyeFarOutInsideTheSceneMissesNoHitNearSmallObjects) {
    SceneDescription d = twoBoxesAndABall();
    d.objects.push_back(object(SphereDesc{{3e4, 2e4, -3e4}, 1.0}, "m"));
    const Scene scene(d);
    int hits = 0;
    EXPECT_EQ(edgeRaysBaseGetsWrong(scene, 3e4, &hits), 0);
    EXPECT_GT(hits, 10000);
}

TEST(BaseTracer, HardShadowLeavesOnlyAmbient) {
    const SceneDescription d = floorWithBlocker();
    const Scene scene(d);
    const WhittedTracer tracer(scene);
    RayCounts counts;
    const Ray onBlockerTop{{0, 5, 0.5}, glm::normalize(Vec3(0.1, -1, 0))};
    const Ray underBlocker{{0.2, 1.0, 0.3}, {0, -1, 0}};
    EXPECT_NEAR(tracer.radiance(underBlocker, 0, counts).x, 0.1 * 0.6, 1e-12);
    const Ray inLight{{5, 1.0, 5}, {0, -1, 0}};
    EXPECT_NEAR(tracer.radiance(inLight, 0, counts).x, 0.1 * 0.6 + 0.6, 1e-12);
    EXPECT_NEAR(tracer.radiance(onBlockerTop, 0, counts).x, 0.1 * 0.6 + 0.6, 1e-12);
}

TEST(BaseTracer, ShadeRecordNamesObjectFaceLightsAndOccluders) {
    const SceneDescription d = floorWithBlocker();
    const Scene scene(d);
    const WhittedTracer tracer(scene);
    RayCounts counts;
    ShadeRecord shadowed, lit, miss;
    tracer.radiance({{0.2, 1.0, 0.3}, {0, -1, 0}}, 0, counts, &shadowed);
    EXPECT_EQ(shadowed.object, 0);
    EXPECT_EQ(shadowed.face, 3);  // the floor box's +y face
    ASSERT_EQ(shadowed.lights.size(), 1u);
    EXPECT_EQ(shadowed.lights[0].status, ShadeRecord::LightStatus::Blocked);
    EXPECT_EQ(shadowed.lights[0].occluder, 1);
    tracer.radiance({{5, 1.0, 5}, {0, -1, 0}}, 0, counts, &lit);
    EXPECT_EQ(lit.lights[0].status, ShadeRecord::LightStatus::Lit);
    EXPECT_EQ(lit.reflected, nullptr);
    tracer.radiance({{5, 1.0, 5}, {0, 1, 0}}, 0, counts, &miss);
    EXPECT_EQ(miss.object, -1);
}

TEST(BaseTracer, PointLightInverseSquareFalloff) {
    SceneDescription d;
    d.materials["m"] = diffuse(Color(1.0));
    d.objects.push_back(object(BoxDesc{{-10, -1, -10}, {10, 0, 10}}, "m"));
    LightDesc l = point({0, 2, 0}, Color(8.0));
    l.falloff = LightDesc::Falloff::InverseSquare;
    d.lights.push_back(l);
    const Scene scene(d);
    const WhittedTracer tracer(scene);
    RayCounts counts;
    // Straight below: N·L = 1, distance 2 → 8/4.
    EXPECT_NEAR(tracer.radiance({{0, 1, 0}, {0, -1, 0}}, 0, counts).x, 2.0, 1e-12);
    // At x = 2: distance √8, N·L = 2/√8 → 8/8 · 2/√8.
    EXPECT_NEAR(tracer.radiance({{2, 1, 0}, {0, -1, 0}}, 0, counts).x, 2 / std::sqrt(8.0), 1e-12);
}

SceneDescription glassBoxBetweenWalls() {
    SceneDescription d;
    MaterialDesc glass;
    glass.diffuse = Color(0.0);
    glass.transmit = Color(1.0);
    glass.ior = 1.5;
    d.materials["glass"] = glass;
    d.materials["red"] = diffuse(Color(1, 0, 0));
    d.materials["green"] = diffuse(Color(0, 1, 0));
    d.objects.push_back(object(BoxDesc{{-1, -1, -1}, {1, 1, 1}}, "glass"));
    d.objects.push_back(object(BoxDesc{{-50, 10, -50}, {50, 11, 50}}, "red"));    // ceiling
    d.objects.push_back(object(BoxDesc{{10, -50, -50}, {11, 50, 50}}, "green"));  // +x wall
    d.lights.push_back(point({0, 5, 0}));
    d.lights.push_back(point({5, 0, 0}));
    d.settings.maxDepth = 4;
    return d;
}

TEST(BaseTracer, TotalInternalReflectionSendsEnergyToTheReflection) {
    const SceneDescription d = glassBoxBetweenWalls();
    const Scene scene(d);
    const WhittedTracer tracer(scene);
    RayCounts counts;
    // From inside the glass, meeting the top face 60° from its normal: beyond the critical
    // angle (41.8°), so it reflects down to the +x face, meets that at 30°, and leaves
    // downwards to the green wall. Without TIR it would reach the red ceiling.
    const double a = 60 * M_PI / 180;
    const Color tir = tracer.radiance({{-0.9, 0.5, 0}, {std::sin(a), std::cos(a), 0}}, 1, counts);
    EXPECT_EQ(tir.x, 0.0);
    EXPECT_GT(tir.y, 0.1);
    ShadeRecord record;
    tracer.radiance({{-0.9, 0.5, 0}, {std::sin(a), std::cos(a), 0}}, 1, counts, &record);
    EXPECT_TRUE(record.tir);
    ASSERT_NE(record.reflected, nullptr);
    EXPECT_EQ(record.refracted, nullptr);
    EXPECT_EQ(record.reflected->object, 0);  // meets the glass box's +x face from inside
    ASSERT_NE(record.reflected->refracted, nullptr);
    EXPECT_EQ(record.reflected->refracted->object, 2);  // the green wall
    // At 30° the ray leaves through the top face and sees the red ceiling.
    const double b = 30 * M_PI / 180;
    const Color out = tracer.radiance({{-0.9, 0.5, 0}, {std::sin(b), std::cos(b), 0}}, 1, counts);
    EXPECT_GT(out.x, 0.1);
    EXPECT_EQ(out.y, 0.0);
}

TEST(BaseTracer, RefractionThroughASlabKeepsTheDirection) {
    // A ray entering and leaving a parallel slab keeps its direction and is displaced by
    // t·sin(θ − θt)/cos θt: check where it lands on the ceiling via which wall it hits.
    const SceneDescription d = glassBoxBetweenWalls();
    const Scene scene(d);
    const WhittedTracer tracer(scene);
    RayCounts counts;
    // From below at 20°: enters the bottom face, leaves the top, hits the red ceiling.
    const double a = 20 * M_PI / 180;
    const Color c = tracer.radiance({{-0.3, -3, 0}, {std::sin(a), std::cos(a), 0}}, 0, counts);
    EXPECT_GT(c.x, 0.0);
    EXPECT_EQ(counts.secondary, 2u);  // into the glass, out of it
    // The exit point and direction, traced step by step with the shading functions.
    Hit h1, h2;
    const Ray r0{{-0.3, -3, 0}, {std::sin(a), std::cos(a), 0}};
    ASSERT_TRUE(scene.intersect(r0, 1e-9, kInfinity, &h1));
    const Vec3 t1 = *refractDir(glm::normalize(r0.dir), h1.surface.n, 1 / 1.5);
    ASSERT_TRUE(scene.intersect({h1.surface.p, t1}, 1e-6, kInfinity, &h2));
    const double thetaT = std::asin(std::sin(a) / 1.5);
    EXPECT_NEAR(h2.surface.p.x - h1.surface.p.x, 2 * std::tan(thetaT), 1e-9);
    const Vec3 t2 = *refractDir(t1, -h2.surface.n, 1.5);
    EXPECT_NEAR(t2.x, std::sin(a), 1e-9);
    EXPECT_NEAR(t2.y, std::cos(a), 1e-9);
}

TEST(BaseTracer, AHugeIorRefractsToAUnitDirection) {
    // η·I + (η·cosI − cosT)·N cancelled to a zero vector for an ior of 1e17 at normal
    // incidence, and its NaN direction made Embree abort the process (a bad-input hunt).
    const Vec3 N(0, 0, 1);
    for (double eta : {1e17, 1e300, 1e-17, 1.5, 1.0}) {
        for (double tilt : {0.0, 1e-9, 1e-3}) {
            const Vec3 I = glm::normalize(Vec3(tilt, 0, -1));
            const std::optional<Vec3> t = refractDir(I, N, eta);
            if (!t)
                continue;  // total internal reflection
            EXPECT_NEAR(glm::length(*t), 1.0, 1e-12) << eta << " " << tilt;
            EXPECT_LT(t->z, 0.0) << eta << " " << tilt;
        }
    }
    EXPECT_EQ(*refractDir(glm::normalize(Vec3(0.3, 0, -1)), N, 1.0),
              glm::normalize(Vec3(0.3, 0, -1)));  // the tree bound relies on it
    // And the same through a render: a glass box of ior 1e17, seen head on.
    SceneDescription d = glassBoxBetweenWalls();
    for (auto& [name, m] : d.materials)
        if (m.transmit != Color(0.0))
            m.ior = 1e17;
    const Scene scene(d);
    const WhittedTracer tracer(scene);
    RayCounts counts;
    for (double x : {-0.3, 0.0, 0.2}) {
        const Color c = tracer.radiance({{x, -3, 0}, {0, 1, 0}}, 0, counts);
        EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
    }
}

TEST(BaseTracer, ARayEmbreeCannotTraceHitsNothing) {
    // Embree asserts on a non-finite or out-of-range ray and aborts: the scene refuses it.
    const SceneDescription d = glassBoxBetweenWalls();
    const Scene scene(d);
    Hit hit;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const Ray& r : {Ray{{0, -3, 0}, {nan, 1, 0}}, Ray{{0, -3, 0}, {0, 1e30, 0}},
                         Ray{{0, nan, 0}, {0, 1, 0}}}) {
        EXPECT_FALSE(scene.intersect(r, 1e-9, kInfinity, &hit));
        EXPECT_FALSE(scene.occluded(r, 1e-9, kInfinity));
    }
}

TEST(SceneBuild, WhatOnlyTheBuildFindsIsASceneErrorAtItsJsonPath) {
    // A texture file that exists but does not decode, and an object beyond the coordinates
    // irt can trace, pass the loader: building names the file and the place (they exited
    // 1 with an unlocated message).
    const fs::path dir = fs::temp_directory_path() / ("irt-build-" + std::to_string(::getpid()));
    fs::create_directories(dir / "textures");
    // Not a PNG at all: a PNG cut short makes libpng longjmp out of OIIO's C++ frames,
    // which leaks OIIO's error string (31 bytes, under LeakSanitizer), not ours.
    { std::ofstream(dir / "textures" / "cut.png") << "not an image"; }
    const std::string head = R"({"format": "irt-scene", "version": 1,
        "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 45},)";
    auto buildError = [&](const std::string& rest) {
        const fs::path file = dir / "s.json";
        { std::ofstream(file) << head << rest << "}"; }
        const SceneDescription desc = loadScene(file);
        try {
            Scene scene(desc);
        } catch (const SceneError& e) {
            EXPECT_EQ(e.file(), file);
            return e;
        }
        ADD_FAILURE() << "built: " << rest;
        return SceneError("", "", 0, 0, "");
    };
    SceneError e = buildError(R"("textures": {"t": {"file": "textures/cut.png"}},
        "materials": {"m": {"texture": "t"}},
        "objects": [{"type": "sphere", "material": "m", "center": [0, 0, 0], "radius": 1}])");
    EXPECT_EQ(e.jsonPath(), "textures.t.file");
    EXPECT_NE(e.message().find("cut.png"), std::string::npos) << e.what();
    e = buildError(R"("materials": {"m": {}}, "objects": [{"type": "group", "children": [
        {"type": "sphere", "material": "m", "center": [0, 0, 0], "radius": 1},
        {"type": "sphere", "material": "m", "center": [0, 0, -1e17], "radius": 1}]}])");
    EXPECT_EQ(e.jsonPath(), "objects[0].children[1]");
    EXPECT_NE(e.message().find("beyond the 1e15"), std::string::npos) << e.what();
    // A thin cylinder a 1e300 long: its transformed box is NaN, which std::max dropped, so
    // it reached the linetrees (found by fuzzing).
    e = buildError(R"("materials": {"m": {}}, "objects": [{"type": "cylinder", "material": "m",
        "base": [-3, 0.3, 1.5], "top": [3, -1e300, 1.5], "radius": 0.0005}])");
    EXPECT_EQ(e.jsonPath(), "objects[0]");
    EXPECT_NE(e.message().find("overflow"), std::string::npos) << e.what();
    // A subnormal scale, whose inverse overflows, exited 1 with "transform overflows" and
    // no place; two scales of 1e-200 make nothing, which rendered as an empty image (the
    // fuzz review).
    e = buildError(R"("materials": {"m": {}}, "objects": [{"type": "group",
        "transform": {"scale": [1, 1e-310, 1]}, "children": [
        {"type": "sphere", "material": "m", "center": [0, 0, 0], "radius": 1}]}])");
    EXPECT_EQ(e.jsonPath(), "objects[0].transform");
    EXPECT_NE(e.message().find("overflows"), std::string::npos) << e.what();
    for (const char* scale : {"1e-200", "1e200"}) {
        e = buildError(std::string(R"("materials": {"m": {}}, "objects": [{"type": "group",
        "transform": {"scale": )") +
                       scale + R"(}, "children": [
        {"type": "sphere", "material": "m", "center": [0, 0, 0], "radius": 1,
         "transform": {"scale": )" +
                       scale + "}}]}]");
        EXPECT_EQ(e.jsonPath(), "objects[0].children[0]") << scale;
        EXPECT_NE(e.message().find("scales it to nothing"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

TEST(BaseTracer, MirrorsRecurseToMaxDepth) {
    SceneDescription d;
    MaterialDesc mirror;
    mirror.diffuse = Color(0.0);
    mirror.reflect = Color(0.5);
    d.materials["mirror"] = mirror;
    d.objects.push_back(object(BoxDesc{{-10, -10, -1}, {10, 10, 0}}, "mirror"));
    d.objects.push_back(object(BoxDesc{{-10, -10, 5}, {10, 10, 6}}, "mirror"));
    d.settings.background = Color(1.0);
    for (int depth : {0, 1, 3}) {
        d.settings.maxDepth = depth;
        const Scene scene(d);
        const WhittedTracer tracer(scene);
        RayCounts counts;
        tracer.traceEye({{0, 0, 2}, {0, 0, -1}}, counts);
        EXPECT_EQ(counts.secondary, std::uint64_t(depth));
    }
}

TEST(BaseTracer, SameImageForAnyThreadCount) {
    SceneDescription d = glassBoxBetweenWalls();
    d.camera.eye = {-4, 3, 6};
    d.camera.target = {0, 0, 0};
    const Scene scene(d);
    const Camera camera(d.camera, 97, 61);
    RenderOptions one;
    one.threads = 1;
    RenderOptions two;
    two.threads = 2;
    two.tileSize = 7;
    const FrameResult a = renderBase(scene, camera, one);
    const FrameResult b = renderBase(scene, camera, two);
    EXPECT_EQ(a.image.pixels(), b.image.pixels());
    EXPECT_EQ(a.rays.total(), b.rays.total());
}

TEST(BaseTracer, CancelStopsEarly) {
    const SceneDescription d = floorWithBlocker();
    const Scene scene(d);
    CancelToken cancel;
    cancel.cancel();
    const FrameResult f = renderBase(scene, Camera(d.camera, 64, 64), {}, nullptr, &cancel);
    EXPECT_TRUE(f.cancelled);
    EXPECT_EQ(f.rays.eye, 0u);
}

// Glass inside glass inside glass, the eye inside: every ray reflects and refracts down to
// max_depth 40, 2^41 rays a pixel. The cancel token was polled only between tiles, so Esc,
// an undo or closing the studio waited for hours (the studio review).
const fs::path kNestedGlass = IRT_SOURCE_DIR "/tests/data/good_scenes/nested_glass_deep.json";

TEST(BaseTracer, ACancelEndsATreeThatDoublesAtEveryLevel) {
    SceneDescription d = loadScene(kNestedGlass);
    const Ray ray = Camera(d.camera, 16, 12).eyeRay(8, 6);
    {
        const Scene scene(d);
        CancelToken cancel;
        cancel.cancel();
        const WhittedTracer tracer(scene, &cancel);
        RayCounts counts;
        tracer.radiance(ray, 0, counts);
        EXPECT_TRUE(tracer.truncated());
        // Cut at kCancelPollDepth, where the tree has doubled at every level on the way.
        EXPECT_LE(counts.secondary, std::uint64_t(2) << kCancelPollDepth);
        EXPECT_GE(counts.secondary, std::uint64_t(1) << (kCancelPollDepth - 1));
    }
    // Not cancelled, nothing is cut, below the depth that polls or past it.
    for (int depth : {kCancelPollDepth - 2, kCancelPollDepth + 2}) {
        d.settings.maxDepth = depth;
        const Scene scene(d);
        CancelToken cancel;
        const WhittedTracer tracer(scene, &cancel);
        const WhittedTracer plain(scene);
        RayCounts a, b;
        EXPECT_EQ(tracer.radiance(ray, 0, a), plain.radiance(ray, 0, b));
        EXPECT_FALSE(tracer.truncated());
        EXPECT_EQ(a.secondary, b.secondary);
        if (depth > kCancelPollDepth) {  // more than a tree cut at the polling depth holds
            EXPECT_GT(a.secondary, std::uint64_t(2) << kCancelPollDepth);
        }
    }
}

TEST(BaseTracer, ACancelledFrameOfEndlessTreesComesBack) {
    const SceneDescription d = loadScene(kNestedGlass);
    const Scene scene(d);
    CancelToken cancel;
    std::thread stopper([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        cancel.cancel();
    });
    RenderOptions two;
    two.threads = 2;
    // Without the cut this returns in about a day.
    const FrameResult f = renderBase(scene, Camera(d.camera, 16, 12), two, nullptr, &cancel);
    stopper.join();
    EXPECT_TRUE(f.cancelled);
}

}  // namespace
}  // namespace irt
