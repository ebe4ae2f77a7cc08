// SPDX-License-Identifier: MIT
// The bound through the ray tree (interp/tree_bound.h): mirrors, glass and image textures
// are interpolated where the bound proves them, and never beyond ε of the base tracer; the
// refraction arithmetic finds total internal reflection where it happens.
#include <random>

#include <gtest/gtest.h>

#include "interp/interp_renderer.h"
#include "interp/lia_geometry.h"
#include "interp/verify.h"
#include "interp_test_util.h"
#include "property_util.h"
#include "render/texture.h"
#include "scene/load.h"

namespace irt {
namespace {

ObjectDesc polygon(const std::string& material, std::vector<Vec3> vertices) {
    ObjectDesc o;
    o.material = material;
    o.shape = PolygonDesc{std::move(vertices)};
    return o;
}

ObjectDesc sphere(const std::string& material, const Vec3& c, double r) {
    ObjectDesc o;
    o.material = material;
    o.shape = SphereDesc{c, r};
    return o;
}

LightDesc pointLight(const Vec3& p, double power) {
    LightDesc l;
    l.name = "lamp";
    l.position = p;
    l.color = Color(power);
    return l;
}

/// A mirror floor in front of a big matte wall, lit from above and in front.
SceneDescription mirrorFloor() {
    SceneDescription d;
    MaterialDesc mirror;
    mirror.diffuse = Color(0.05);
    mirror.reflect = Color(0.85);
    d.materials["mirror"] = mirror;
    MaterialDesc wall;
    wall.diffuse = Color(0.7, 0.6, 0.5);
    d.materials["wall"] = wall;
    d.objects.push_back(polygon("mirror", {{-6, 0, -6}, {-6, 0, 4}, {6, 0, 4}, {6, 0, -6}}));
    d.objects.push_back(polygon("wall", {{-8, -1, -7}, {8, -1, -7}, {8, 9, -7}, {-8, 9, -7}}));
    d.lights.push_back(pointLight({0, 6, 3}, 0.9));
    d.settings.ambient = Color(0.05);
    d.camera.eye = {0, 2.5, 6};
    d.camera.target = {0, 0.5, -3};
    return d;
}

/// A glass ball in front of a matte wall.
SceneDescription glassBall() {
    SceneDescription d;
    MaterialDesc glass;
    glass.diffuse = Color(0.0);
    glass.reflect = Color(0.05);
    glass.transmit = Color(0.9);
    glass.ior = 1.5;
    d.materials["glass"] = glass;
    MaterialDesc wall;
    wall.diffuse = Color(0.3, 0.6, 0.8);
    d.materials["wall"] = wall;
    d.objects.push_back(sphere("glass", {0, 0, 0}, 1.0));
    d.objects.push_back(polygon("wall", {{-9, -9, -4}, {9, -9, -4}, {9, 9, -4}, {-9, 9, -4}}));
    d.lights.push_back(pointLight({1, 2, 8}, 0.9));
    d.settings.ambient = Color(0.1);
    d.settings.background = Color(0.2, 0.2, 0.25);
    d.camera.eye = {0, 0, 4.5};
    d.camera.target = {0, 0, 0};
    return d;
}

/// A tilted glass slab in front of a matte wall, lit from the side.
SceneDescription glassSlab() {
    SceneDescription d = glassBall();
    d.materials["glass"].reflect = Color(0.0);
    ObjectDesc slab;
    slab.material = "glass";
    slab.shape = BoxDesc{{-1.5, -1, -0.2}, {1.5, 1, 0.2}};
    TransformDesc t;
    t.rotateDeg = {0, 20, 0};
    slab.transform = t;
    d.objects[0] = slab;
    d.lights[0].position = {7, 3, 1};
    d.camera.fovYDeg = 40.0;
    return d;
}

/// A floor with a smooth image texture.
SceneDescription texturedFloor() {
    SceneDescription d;
    TextureDesc tex;
    tex.kind = TextureDesc::Kind::File;
    tex.file = "textures/sunset.png";
    tex.resolvedPath = std::filesystem::path(IRT_SOURCE_DIR) / "scenes/textures/sunset.png";
    d.textures["sunset"] = tex;
    MaterialDesc floor;
    floor.diffuse = Color(0.9);
    floor.texture = "sunset";
    d.materials["floor"] = floor;
    d.objects.push_back(polygon("floor", {{-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}}));
    d.lights.push_back(pointLight({1, 5, 2}, 0.9));
    d.settings.ambient = Color(0.1);
    d.camera.eye = {0, 3, 5};
    d.camera.target = {0, 0, 0};
    return d;
}

struct Outcome {
    std::uint64_t violations = 0;
    double maxRatio = 0.0;
    std::uint64_t interpolatedOn = 0;  ///< interpolated pixels on the object asked about
    std::uint64_t pixelsOn = 0;
    std::uint64_t umbraUnprovenOn = 0;  ///< of those, slow because a shadow was unproven
};

Outcome renderAndVerify(const SceneDescription& d, const CameraDesc& view, double eps, int object,
                        int w = 160, int h = 120) {
    const Scene scene(d);
    const Camera camera(view, w, h);
    const FrameResult base = renderBase(scene, camera, {});
    InterpOptions o = smallImageOptions();
    o.epsilon = eps;
    InterpRenderer r(scene, o);
    const InterpFrame f = r.render(camera, {});
    const VerifyResult v = verifyFrame(f.frame.image, base.image, eps);
    Outcome out{v.violations, v.maxRatio, 0, 0, 0};
    for (const PixelInfo& p : f.pixels) {
        if (p.object != object)
            continue;
        ++out.pixelsOn;
        out.interpolatedOn += p.path == PixelPath::Interpolate;
        out.umbraUnprovenOn += p.detail && std::string(p.detail) == "umbra unproven";
    }
    return out;
}

TEST(TreeBound, MirrorReflectionsAreInterpolatedWithinEpsilon) {
    const SceneDescription d = mirrorFloor();
    for (double eps : {0.05, 0.1, 0.5}) {
        const Outcome o = renderAndVerify(d, d.camera, eps, 0);
        EXPECT_EQ(o.violations, 0u) << eps << " max ratio " << o.maxRatio;
        EXPECT_GT(o.pixelsOn, 1000u);
        // The wall seen in the mirror is smooth: most of the mirror can be interpolated.
        EXPECT_GT(o.interpolatedOn, o.pixelsOn / 4) << eps;
    }
}

TEST(TreeBound, GlassStaysWithinEpsilon) {
    // A glass ball is a lens: over a 4D cell its refracted bundles fan out across the wall,
    // so few of its cells are provable; whatever is interpolated must hold.
    const SceneDescription d = glassBall();
    for (double eps : {0.1, 0.5}) {
        const Outcome o = renderAndVerify(d, d.camera, eps, 0);
        EXPECT_EQ(o.violations, 0u) << eps << " max ratio " << o.maxRatio;
        EXPECT_GT(o.pixelsOn, 1000u);
    }
    // Through a flat slab the refracted bundles stay tighter: at a loose ε the bound proves
    // part of it (the self-shadowing of the slab's inside proven too). Only just: the cells
    // the cost model lets it reach are near the limit (at a 45° field of view, none pass).
    const SceneDescription s = glassSlab();
    for (double eps : {0.1, 0.5}) {
        const Outcome o = renderAndVerify(s, s.camera, eps, 0, 320, 240);
        EXPECT_EQ(o.violations, 0u) << eps << " max ratio " << o.maxRatio;
        if (eps == 0.5) {
            EXPECT_GT(o.interpolatedOn, o.pixelsOn / 20);
        }
    }
}

TEST(TreeBound, ImageTexturesAreInterpolatedWithinEpsilon) {
    const SceneDescription d = texturedFloor();
    for (double eps : {0.05, 0.1, 0.5}) {
        const Outcome o = renderAndVerify(d, d.camera, eps, 0);
        EXPECT_EQ(o.violations, 0u) << eps << " max ratio " << o.maxRatio;
        EXPECT_GT(o.interpolatedOn, 0u) << eps;
    }
}

TEST(TreeBound, CheckerEdgesAreInterpolatedAtTheEyeRaysOwnUv) {
    // Cells across a check edge stay valid: a pixel is looked up at its own (u,v), its
    // traced hit's on the interpolate path, not at an interpolated one. So the pixels on the
    // edges themselves are interpolated, each in its own check's colour.
    SceneDescription d = texturedFloor();
    const TextureDesc checker = contrastChecker();
    d.textures["sunset"] = checker;
    const Scene scene(d);
    const int w = 240, h = 180;
    const Camera camera(d.camera, w, h);
    const FrameResult base = renderBase(scene, camera, {});
    for (double eps : {0.05, 0.2}) {
        InterpOptions o = smallImageOptions();
        o.epsilon = eps;
        InterpRenderer r(scene, o);
        const InterpFrame f = r.render(camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, eps);
        EXPECT_EQ(v.violations, 0u) << eps << " max ratio " << v.maxRatio;
        const CheckEdgeCounts n = countCheckEdges(f, base.image, 0, PixelPath::Interpolate);
        EXPECT_GT(n.onPath, n.pixels / 2) << eps;
        ASSERT_GT(n.edges, 100u);
        // When the band's pixels were traced instead, 362 of 1800 were interpolated.
        EXPECT_GT(n.edgesOnPath, n.edges * 3 / 4) << eps;
    }

    // Interpolant::at itself looks the texture up at the (u,v) it is given, on either side
    // of an edge whatever the corners' (u,v) (0.1 → 0.3 along axis 0, the edge at 1/6).
    const Texture tex = Texture::make("checker", checker);
    Interpolant in;
    in.valid = true;
    in.textured = std::make_unique<TexturedSamples>();
    TexturedSamples& ts = *in.textured;
    ts.texture = &tex;
    ts.tint = Color(0.5);
    for (int k = 0; k < 16; ++k) {
        ts.uv[k] = {k & 1 ? 0.3 : 0.1, 0.55};
        ts.weight[k] = Color(k & 1 ? 2.0 : 1.0);
        ts.rest[k] = Color(0.01);
    }
    const RayCoords lo{0, 0, 0, 0}, hi{1, 1, 1, 1};
    for (const Vec2 uv : {Vec2(1.0 / 6.0 - 1e-9, 0.55), Vec2(1.0 / 6.0 + 1e-9, 0.55)})
        EXPECT_EQ(in.at(lo, hi, {0.25, 0.5, 0.5, 0.5}, uv),
                  tex.lookup(uv) * Color(0.5) * Color(1.25) + Color(0.01));
    EXPECT_NE(tex.lookup({1.0 / 6.0 - 1e-9, 0.55}), tex.lookup({1.0 / 6.0 + 1e-9, 0.55}));

    // uvAlong: the (u,v) where a ray meets the face's plane, here y = 0 with u = x/4,
    // v = z/4; refused along the plane, and where rounding could cross a check edge.
    ts.map.c = Vec3(0.0);
    ts.map.normal = Vec3(0, 1, 0);
    ts.map.gu = Vec3(0.25, 0, 0);
    ts.map.gv = Vec3(0, 0, 0.25);
    const Vec3 eye(0.1, 2.0, -0.3);
    auto towards = [&](const Vec3& p) { return ts.uvAlong(eye, p - eye); };
    const auto uv = towards({0.5, 0.0, 1.3});
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x, 0.125, 1e-15);
    EXPECT_NEAR(uv->y, 0.325, 1e-15);
    EXPECT_FALSE(ts.uvAlong(eye, {1.0, 0.0, 0.0}).has_value());
    // u = 1/6 (x = 2/3) is a check edge; a hit 1e-7 from it in u is kept, 1e-12 is not.
    EXPECT_TRUE(towards({4.0 * (1.0 / 6.0 + 1e-7), 0.0, 1.3}).has_value());
    EXPECT_FALSE(towards({4.0 * (1.0 / 6.0 + 1e-12), 0.0, 1.3}).has_value());
}

TEST(TreeBound, CheckAroundRefusesAUvWithinRoundingOfACheckEdge) {
    // 6 checks per unit: edges at multiples of 1/6. A (u,v) nearer an edge than the
    // rounding pad, in u or in v, could be looked up in either check by base and by a pixel.
    const Texture tex = Texture::make("checker", contrastChecker());
    const double edge = 1.0 / 6.0, pad = kUvRoundingPad * (edge + 1.0);
    ASSERT_EQ(checkAround(tex, Vec2(0.5 * edge, 0.5 * edge)),
              std::optional(tex.checkIndex(Vec2(0.5 * edge))));
    for (const double off : {0.0, 0.5 * pad, -0.5 * pad}) {
        EXPECT_FALSE(checkAround(tex, Vec2(edge + off, 0.5 * edge))) << off;
        EXPECT_FALSE(checkAround(tex, Vec2(0.5 * edge, edge + off))) << off;
    }
    EXPECT_EQ(checkAround(tex, Vec2(edge + 2.0 * pad, 0.5 * edge)),
              std::optional(tex.checkIndex(Vec2(1.5 * edge, 0.5 * edge))));
    // The pad grows with |uv|, as rounding does: 10⁻⁸ past an edge near u = 10⁶ is within it.
    const double far = 1e6 + edge;  // 6·10⁶ + 1 checks from the origin
    EXPECT_FALSE(checkAround(tex, Vec2(far + 1e-8, 0.5 * edge)));
    EXPECT_TRUE(checkAround(tex, Vec2(far + 0.5 * edge, 0.5 * edge)));
}

TEST(TreeBound, TextureBoundsTheRadianceFromBelowWhateverTheSignOfW) {
    // L = T·ρ_d·W + S with T ∈ [0.2, 0.9] (a checker's colours), ρ_d = 1, W ≥ −0.5 (a linear
    // interval's lower end may dip below 0) and S ≥ 0.3: L ≥ 0.9·(−0.5) + 0.3 = −0.15, not
    // 0.2·(−0.5) + 0.3 = 0.2. Too high a lower end would loosen the relative tolerance.
    TextureDesc checker;
    checker.kind = TextureDesc::Kind::Checker;
    checker.checkerColors = {Color(0.2), Color(0.9)};
    const Texture tex = Texture::make("checker", checker);
    TextureBoundParts parts;
    parts.u = {0.0, 1.0};
    parts.v = {0.0, 1.0};
    parts.wError = {0.1, 0.1, 0.1};
    parts.wLower = {-0.5, 0.5, 0.5};
    parts.wUpper = {1.0, 1.0, 1.0};
    parts.sError = {0.01, 0.01, 0.01};
    parts.sLower = {0.3, 0.3, 0.3};
    const TextureBound b = boundTexture(parts, tex, Color(1.0));
    ASSERT_TRUE(b.ok);
    EXPECT_LE(b.lower[0], -0.15 + 1e-12);
    EXPECT_GE(b.lower[0], -0.15 - 1e-12);
    EXPECT_NEAR(b.lower[1], 0.2 * 0.5 + 0.3, 1e-12);   // W ≥ 0.5: the darker colour
    EXPECT_NEAR(b.error[0], 0.9 * 0.1 + 0.01, 1e-12);  // the brighter colour times e_W
}

TEST(TreeBound, CsgFacesAreInterpolatedWithinEpsilon) {
    const SceneDescription d = loadScene(std::filesystem::path(IRT_SOURCE_DIR) / "scenes/csg.json");
    const Scene scene(d);
    // Small CSG objects: the cost model lets cells get fine enough only at a larger size.
    const Camera camera(d.camera, 480, 360);
    const FrameResult base = renderBase(scene, camera, {});
    for (double eps : {0.05, 0.2}) {
        InterpOptions o = smallImageOptions();
        o.epsilon = eps;
        InterpRenderer r(scene, o);
        const InterpFrame f = r.render(camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, eps);
        EXPECT_EQ(v.violations, 0u) << eps << " max ratio " << v.maxRatio;
        std::uint64_t onCsg = 0, interpolatedOnCsg = 0;
        for (const PixelInfo& p : f.pixels) {
            if (p.object < 0 || !scene.objects()[p.object].isCsg())
                continue;
            ++onCsg;
            interpolatedOnCsg += p.path == PixelPath::Interpolate;
        }
        EXPECT_GT(onCsg, 4000u);
        // Most of the CSG in this scene reflects (not followed yet); some faces are proven.
        EXPECT_GT(interpolatedOnCsg, 100u) << eps;
    }
}

TEST(TreeBound, RandomViewsOfMirrorsAndGlassStayWithinEpsilon) {
    // Adversarial cameras: anywhere around the objects, looking at a random point of them,
    // so bundles graze faces, cross silhouettes and meet the wall's edges.
    std::mt19937_64 rng(20261213);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (const SceneDescription& d : {mirrorFloor(), glassBall()}) {
        for (int k = 0; k < 8; ++k) {
            CameraDesc c = d.camera;
            c.eye = Vec3(6 * u(rng), 0.3 + 4 * std::abs(u(rng)), 3 + 4 * std::abs(u(rng)));
            c.target = Vec3(u(rng), 0.5 * std::abs(u(rng)), -2 * std::abs(u(rng)));
            const double eps = k % 2 ? 0.05 : 0.2;
            const Outcome o = renderAndVerify(d, c, eps, 0, 96, 72);
            EXPECT_EQ(o.violations, 0u) << "view " << k << " max ratio " << o.maxRatio;
        }
    }
}

/// A floor under a ceiling of two overlapping slabs (or one CSG union of them, the second
/// slab cut by a large sphere), the sun above them and a lamp below.
SceneDescription floorUnderSlabs(bool csg) {
    SceneDescription d;
    MaterialDesc matte;
    matte.diffuse = Color(0.7, 0.6, 0.5);
    d.materials["matte"] = matte;
    d.objects.push_back(polygon("matte", {{-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}}));
    std::vector<ObjectDesc> slabs;
    for (const auto& [lo, hi] : {std::pair{Vec3(-12, 6, -12), Vec3(0.2, 6.2, 12)},
                                 std::pair{Vec3(-0.2, 6, -12), Vec3(12, 6.2, 12)}}) {
        ObjectDesc slab;
        slab.material = "matte";
        slab.shape = BoxDesc{lo, hi};
        slabs.push_back(slab);
    }
    if (csg) {
        ObjectDesc cut;
        cut.shape = CsgDesc{CsgOp::Intersection};
        // The sphere cuts the slab's far corners (13.4 from its centre), not the part
        // above the floor's shadow shafts (within 8.1).
        cut.children = {slabs[1], sphere("matte", {6, 6.1, 0}, 9.0)};
        ObjectDesc roof;
        roof.material = "matte";
        roof.shape = CsgDesc{CsgOp::Union};
        roof.children = {slabs[0], cut};
        d.objects.push_back(roof);
    } else {
        d.objects.insert(d.objects.end(), slabs.begin(), slabs.end());
    }
    LightDesc sun;
    sun.name = "sun";
    sun.type = LightDesc::Type::Directional;
    sun.direction = glm::normalize(Vec3(-0.3, -1.0, -0.2));
    d.lights.push_back(sun);
    d.lights.push_back(pointLight({1, 4.5, 1}, 0.6));
    d.settings.ambient = Color(0.1);
    d.camera.eye = {0, 2.2, 4.5};
    d.camera.target = {0, 0, -0.5};
    return d;
}

TEST(TreeBound, AShadowSharedByTwoOccludersIsProvenPartByPart) {
    // Where a floor cell's shaft to the sun crosses the seam, neither slab alone holds the
    // cell's shadow; each half (or quarter) of the cell lies in one's. The same holds for
    // the convex parts of one CSG roof.
    for (bool csg : {false, true}) {
        const SceneDescription d = floorUnderSlabs(csg);
        for (double eps : {0.05, 0.2}) {
            const Outcome o = renderAndVerify(d, d.camera, eps, 0);
            EXPECT_EQ(o.violations, 0u) << csg << " " << eps << " max ratio " << o.maxRatio;
            EXPECT_GT(o.pixelsOn, 12000u);
            // One slab per cell left 346 pixels over the seam's shadow unproven, three
            // halvings of the cell 12; a CSG roof, not convex, left every shadowed cell.
            EXPECT_EQ(o.umbraUnprovenOn, 0u) << csg << " " << eps;
            EXPECT_GT(o.interpolatedOn, o.pixelsOn * 8 / 10) << csg << " " << eps;
        }
    }
}

TEST(TreeBound, RefractionFindsTotalInternalReflection) {
    // Rays inside glass (η = 1.5 → 1) leaving through a plane: TIR beyond the critical angle
    // asin(1/1.5) ≈ 41.8°. Bundles of directions well inside, well outside and across it.
    using lia::PlainArith;
    const PlainArith ar{RayCoords{0, 0, 0, 0}};
    const lia::V3<Interval> n{Interval(0.0), Interval(0.0), Interval(-1.0)};  // faces −I
    auto bundleAt = [&](double degLo, double degHi) {
        const double lo = degLo * M_PI / 180, hi = degHi * M_PI / 180;
        const Interval s(std::sin(lo), std::sin(hi)), c(std::cos(hi), std::cos(lo));
        return lia::V3<Interval>{s, Interval(0.0), c};
    };
    Interval k;
    EXPECT_TRUE(lia::refracted(ar, bundleAt(10, 30), n, 1.5, &k).has_value());
    EXPECT_TRUE(k.isAbove(0.0));
    EXPECT_FALSE(lia::refracted(ar, bundleAt(50, 70), n, 1.5, &k).has_value());
    EXPECT_TRUE(k.isBelow(0.0));
    EXPECT_FALSE(lia::refracted(ar, bundleAt(35, 48), n, 1.5, &k).has_value());
    EXPECT_TRUE(k.containsZero());
}

}  // namespace
}  // namespace irt
