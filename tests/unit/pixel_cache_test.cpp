// SPDX-License-Identifier: MIT
// The pixel cache (SPEC 8, beyond the paper): after an edit, from the same camera, only the
// pixels the edit can reach are rendered again, and every frame stays within ε of a fresh
// base render; the cache can be turned off and on between frames.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "edit/scene_change.h"
#include "edit/scene_document.h"
#include "edit/scene_edits.h"
#include "edit_test_util.h"
#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "interp_test_util.h"

namespace irt {
namespace {

using testing::addNewcomer;
using testing::kHeight;
using testing::kWidth;
using testing::removeMirror;
using testing::replace;
using testing::Session;

// The traced pixels of frame `f` (some of them kept, moved to a new ρ_d or shaded again at
// their hit) against a fresh base render of the session's scene: equal up to float rounding.
void expectTracedPixelsMatchBase(const Session& s, const InterpFrame& f) {
    const Camera camera(s.doc().description().camera, kWidth, kHeight);
    const FrameResult base = renderBase(s.scene(), camera, {});
    std::uint64_t slow = 0, off = 0;
    for (size_t p = 0; p < f.pixels.size(); ++p) {
        if (f.pixels[p].path != PixelPath::Slow)
            continue;
        ++slow;
        const glm::vec3 d = glm::abs(f.frame.image.pixels()[p] - base.image.pixels()[p]);
        off += std::max({d.x, d.y, d.z}) > 1e-4f ? 1 : 0;
    }
    EXPECT_GT(slow, 0u);
    EXPECT_EQ(off, 0u) << "traced pixels away from the base tracer's radiance";
}

// The pixel cache: every edit kind, each frame from the same camera within ε of a fresh base
// render, with the pixels the edit cannot reach taken from the last frame.
TEST(PixelCache, ReusesOnlyWhatTheEditCannotReach) {
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("shadows.json", o);
    const InterpFrame first = s.renderAndVerify("first frame");
    EXPECT_EQ(first.reusedPixels, 0u);
    const InterpFrame again = s.renderAndVerify("same camera, no edit");
    EXPECT_EQ(again.reusedPixels, std::uint64_t(kWidth) * kHeight);

    const EditStats mat = s.edit(replace("/materials/red/diffuse", {0.1, 0.6, 0.1}));
    EXPECT_GT(mat.pixelsKept, 0u);
    EXPECT_LT(mat.pixelsKept, std::uint64_t(kWidth) * kHeight);  // the red objects are seen
    const InterpFrame afterMat = s.renderAndVerify("material edit");
    EXPECT_EQ(afterMat.reusedPixels, mat.pixelsKept);

    s.edit(replace("/lights/0/color", {0.9, 0.3, 0.1}));
    const InterpFrame afterColour = s.renderAndVerify("light colour edit");
    EXPECT_GT(afterColour.reusedPixels, 0u);
    s.edit(replace("/lights/0/color", {0.02, 0.02, 0.02}));
    s.renderAndVerify("light dimmed");

    s.edit(replace("/objects/8/max", {0.5, 2.0, 0.5}));
    const InterpFrame grown = s.renderAndVerify("pillar grown");
    EXPECT_GT(grown.reusedPixels, 0u);
    s.edit(removeMirror());
    s.renderAndVerify("mirror deleted");
    s.edit(addNewcomer());
    s.renderAndVerify("box added");
    // Two edits between frames: both are applied to the cache.
    s.edit(replace("/materials/floor/diffuse", {0.3, 0.3, 0.5}));
    s.edit(replace("/objects/6/radius", 0.6));  // the cone (the mirror went)
    s.renderAndVerify("two edits, one frame");

    // A light moved: its traced pixels without reflections are kept, and shade it afresh
    // (the next test).
    const EditStats moved = s.edit(replace("/lights/0/position", {0.0, 1.5, -1.5}));
    EXPECT_TRUE(moved.reset);
    EXPECT_GT(moved.pixelsKept, 0u);
    const InterpFrame afterMove = s.renderAndVerify("light moved");
    EXPECT_EQ(afterMove.reusedPixels, moved.pixelsKept);
    EXPECT_GT(afterMove.relitPixels, 0u);
    // A new ambient colour keeps the traced pixels without reflections (the next test but
    // four); a new recursion depth keeps nothing.
    const EditStats ambient = s.edit(replace("/settings/ambient", {0.07, 0.07, 0.07}));
    const InterpFrame afterAmbient = s.renderAndVerify("ambient changed");
    EXPECT_GT(afterAmbient.reusedPixels, 0u);
    EXPECT_EQ(afterAmbient.reusedPixels, ambient.pixelsKept);
    const EditStats depth = s.edit(replace("/settings/max_depth", 2));
    EXPECT_TRUE(depth.reset);
    EXPECT_EQ(depth.pixelsKept, 0u);
    const InterpFrame afterDepth = s.renderAndVerify("recursion depth changed");
    EXPECT_EQ(afterDepth.reusedPixels, 0u);
    s.edit(replace("/camera/eye", {1.0, 2.5, 6.0}));
    const InterpFrame newCamera = s.renderAndVerify("camera moved");
    EXPECT_EQ(newCamera.reusedPixels, 0u);
}

// A pixel seen in the mirror keeps the hits of its ray tree: an edit its reflection cannot
// see keeps it, one it can see redoes it, and a light colour edit recolours it. (Before,
// every pixel with a reflected ray was traced again after any edit.)
TEST(PixelCache, MirrorPixelsRedoOnlyWhatTheirReflectionSees) {
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("shadows.json", o);
    s.renderAndVerify("first frame");
    InterpFrame f = s.renderAndVerify("same camera, no edit");
    const std::uint64_t total = std::uint64_t(kWidth) * kHeight;
    // The mirror's traced pixels in frame `f`: before, every one was traced again after any
    // edit, so at most total − (pixels on changed objects) − (these) were kept.
    auto mirrorTraced = [&](const InterpFrame& frame) {
        std::uint64_t n = 0;
        for (const PixelInfo& p : frame.pixels)
            n += p.object >= 0 && p.path == PixelPath::Slow &&
                 s.scene().objects()[size_t(p.object)].name == "mirror";
        return n;
    };
    auto onChanged = [&](const InterpFrame& frame) {
        std::uint64_t n = 0;
        for (const PixelInfo& p : frame.pixels)
            n += p.object >= 0 && s.lastChange().shadingChanged[size_t(p.object)];
        return n;
    };
    const std::uint64_t traced = mirrorTraced(f);
    ASSERT_GT(traced, 0u);
    const EditStats st = s.edit(replace("/materials/red/diffuse", {0.1, 0.6, 0.1}));
    const std::uint64_t changed = onChanged(f);
    ASSERT_GT(changed, 0u);
    EXPECT_GT(st.pixelsKept, total - changed - traced) << "no traced mirror pixel kept";
    s.renderAndVerify("red material");
    for (const char* m : {"floor", "white", "dark"}) {
        s.edit(replace(std::string("/materials/") + m + "/diffuse", {0.2, 0.3, 0.4}));
        f = s.renderAndVerify(m);
    }
    const std::uint64_t tracedNow = mirrorTraced(f);
    ASSERT_GT(tracedNow, 0u);
    const EditStats colour = s.edit(replace("/lights/0/color", {0.9, 0.3, 0.1}));
    EXPECT_GT(colour.pixelsKept, total - tracedNow) << "traced mirror pixels not recoloured";
    s.renderAndVerify("light colour, mirror pixels recoloured");
    s.edit(replace("/objects/8/max", {0.5, 2.0, 0.5}));
    s.renderAndVerify("pillar grown");
    s.edit(addNewcomer());
    s.renderAndVerify("box added");
}

// A change of ρ_d alone (a diffuse colour, a texture, a texture's colours) moves a traced
// pixel to the new ρ_d at its hit instead of tracing it again. A specular colour or
// roughness is not linear that way, but it changes no ray: a traced pixel without
// reflections is shaded again at its kept hit, with the lights it saw lit. Both are exact,
// so every traced pixel after the edit matches a fresh base render up to float rounding. A
// material made reflective spawns rays: its traced pixels are redone.
TEST(PixelCache, ADiffuseEditMovesTracedPixelsToTheNewReflectance) {
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("textures.json", o);  // ambient, checkers, images, a shiny textured box
    s.renderAndVerify("first frame");
    InterpFrame f = s.renderAndVerify("same camera, no edit");
    const std::uint64_t total = std::uint64_t(kWidth) * kHeight;
    enum class Expect { Retinted, Reshaded, Redone, Unchecked };
    struct Step {
        const char* what;
        Json patch;
        Expect expect;
    };
    const std::vector<Step> steps = {
        {"floor checker colours",
         replace("/textures/floor_checker/checker/colors", {{0.6, 0.2, 0.2}, {0.1, 0.1, 0.4}}),
         Expect::Retinted},
        {"shiny uv grid's diffuse colour",
         replace("/materials/uvgrid_shiny/diffuse", {0.5, 0.9, 0.4}), Expect::Retinted},
        {"wood drum's texture", replace("/materials/tinted_wood/texture", "uvgrid"),
         Expect::Retinted},
        {"ball's specular", replace("/materials/ball/specular", {0.1, 0.1, 0.1}), Expect::Reshaded},
        {"ball's roughness", replace("/materials/ball/roughness", 0.3), Expect::Reshaded},
        {"shiny grid's specular and diffuse colours",
         Json::array({{{"op", "replace"},
                       {"path", "/materials/uvgrid_shiny/specular"},
                       {"value", {0.6, 0.5, 0.2}}},
                      {{"op", "replace"},
                       {"path", "/materials/uvgrid_shiny/diffuse"},
                       {"value", {0.4, 0.8, 0.9}}}}),
         Expect::Reshaded},
        {"a specular highlight on the matte floor",
         Json::array(
             {{{"op", "add"}, {"path", "/materials/floor/specular"}, {"value", {0.5, 0.5, 0.5}}},
              {{"op", "add"}, {"path", "/materials/floor/roughness"}, {"value", 0.1}}}),
         Expect::Reshaded},
        // Regression: a material added (or removed) shifts the others' indices, which a
        // kept pixel's record must follow, or the next ρ_d edit misses it.
        {"a material added, first by name",
         Json::array({{{"op", "add"},
                       {"path", "/materials/aaa"},
                       {"value", {{"diffuse", {0.5, 0.5, 0.5}}}}}}),
         Expect::Unchecked},
        {"floor diffuse, its index shifted", replace("/materials/floor/diffuse", {0.3, 0.9, 0.6}),
         Expect::Retinted},
        {"floor diffuse and a light's colour at once",
         Json::array(
             {{{"op", "replace"}, {"path", "/materials/floor/diffuse"}, {"value", {0.9, 0.8, 0.5}}},
              {{"op", "replace"}, {"path", "/lights/0/color"}, {"value", {0.5, 0.7, 0.9}}}}),
         Expect::Unchecked},
        // Last: its reflections see the floor, so later floor edits would redo them.
        {"the ball made reflective",
         Json::array(
             {{{"op", "add"}, {"path", "/materials/ball/reflect"}, {"value", {0.3, 0.3, 0.3}}}}),
         Expect::Redone},
    };
    for (const Step& step : steps) {
        SCOPED_TRACE(step.what);
        const EditStats st = s.edit(step.patch);
        const SceneChange& change = s.lastChange();
        std::uint64_t interpolated = 0, traced = 0;  // of frame f, on objects the edit shades anew
        for (const PixelInfo& p : f.pixels) {
            if (p.object < 0 || !change.shadingChanged[size_t(p.object)])
                continue;
            ++(p.path == PixelPath::Slow ? traced : interpolated);
        }
        if (step.expect != Expect::Unchecked) {
            ASSERT_GT(traced, 0u);
        }
        // No reflections here: every traced pixel is Local, and only the interpolated
        // pixels of the changed objects (and, for ρ_d edits, nothing traced) are redone.
        // (At this size no interpolant of theirs is valid: the next test has some.)
        if (step.expect == Expect::Retinted || step.expect == Expect::Reshaded) {
            EXPECT_EQ(st.pixelsKept, total - interpolated);
        }
        if (step.expect == Expect::Redone) {
            EXPECT_EQ(st.pixelsKept, total - interpolated - traced);
        }
        f = s.renderAndVerify(step.what);
        if (step.expect == Expect::Reshaded) {
            // Shaded again with no ray at all: only the rendered pixels trace.
            EXPECT_EQ(f.relitPixels, traced);
            EXPECT_EQ(f.frame.rays.eye, total - f.reusedPixels);
        }
        expectTracedPixelsMatchBase(s, f);
    }
}

// A moved light drops every interpolant (every ray tree records every light), but a traced
// pixel without reflected or refracted rays keeps the other lights' parts: the next frame
// shades the moved light alone at its kept hit, with a shadow ray and no eye ray. That is
// exact up to float rounding, so those pixels match a fresh base render; pixels with a ray
// tree, and interpolated ones, are rendered again.
TEST(PixelCache, AMovedLightIsShadedAfreshAtTheKeptPixels) {
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("shadows.json", o);  // a bulb and the sun, a mirror, pillars that cast shadows
    s.renderAndVerify("first frame");
    InterpFrame f = s.renderAndVerify("same camera, no edit");
    const std::uint64_t total = std::uint64_t(kWidth) * kHeight;
    struct Step {
        const char* what;
        Json patch;
    };
    // A disk seen from behind, lit from the eye's side: shading faces its normal to the eye.
    const Json disk = {{"name", "back_facing_disk"}, {"material", "white"},        {"type", "disk"},
                       {"center", {-0.6, 1.2, 1.6}}, {"normal", {0.0, 0.0, -1.0}}, {"radius", 0.5}};
    const std::vector<Step> steps = {
        {"a disk added", Json::array({{{"op", "add"}, {"path", "/objects/-"}, {"value", disk}}})},
        {"bulb moved", replace("/lights/0/position", {-1.0, 2.5, 1.0})},
        {"bulb moved back", replace("/lights/0/position", {1.5, 3.5, 2.0})},
        {"sun turned", replace("/lights/1/direction", {-0.4, -1.0, -0.2})},
        {"bulb moved and recoloured",
         Json::array(
             {{{"op", "replace"}, {"path", "/lights/0/position"}, {"value", {0, 3, 0}}},
              {{"op", "replace"}, {"path", "/lights/0/color"}, {"value", {0.9, 0.2, 0.1}}}})},
        // After a relit frame the records name the moved light's new segments: a pillar
        // grown into them must still redo the pixels it shadows.
        {"pillar grown", replace("/objects/8/max", {0.5, 2.0, 0.5})},
    };
    for (const Step& step : steps) {
        SCOPED_TRACE(step.what);
        const EditStats st = s.edit(step.patch);
        const bool lightMoved = s.lastChange().onlyLights;
        std::uint64_t traced = 0;  // of frame f: Local or Tree records
        for (const PixelInfo& p : f.pixels) traced += p.path == PixelPath::Slow ? 1 : 0;
        if (lightMoved) {
            EXPECT_TRUE(st.reset);
            EXPECT_EQ(st.alive, st.invalidated);
            EXPECT_GT(st.pixelsKept, 0u);
            EXPECT_LE(st.pixelsKept, total - f.paths[size_t(PixelPath::Interpolate)] -
                                         f.paths[size_t(PixelPath::Fast)]);
        }
        f = s.renderAndVerify(step.what);
        if (lightMoved) {
            EXPECT_GT(f.relitPixels, 0u);
            EXPECT_LE(f.relitPixels, f.reusedPixels);
            // A relit pixel traces no eye ray, a shadow ray at most; the rest were rendered.
            EXPECT_EQ(f.frame.rays.eye, total - f.reusedPixels);
            // The mirror's pixels have ray trees: they are rendered again.
            EXPECT_LT(f.relitPixels, traced);
        }
        expectTracedPixelsMatchBase(s, f);
    }
}

// The ambient colour is in every hit's local shading (ambient·ρ_d) and the background
// colour in every ray that leaves the scene. A new ambient colour re-weights every
// interpolant (its pixels are interpolated again), moves each traced pixel without
// reflections to the new ambient part at its hit (no ray), and keeps the pixels that saw
// only the sky; a traced pixel with a ray tree is redone. A new
// background keeps every pixel whose rays all hit something, and gives the pixels that saw
// only the sky its colour.
TEST(PixelCache, AnAmbientOrBackgroundEditKeepsWhatItCannotReach) {
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("shadows.json", o);  // a mirror, sky above the back wall
    s.renderAndVerify("first frame");
    const InterpFrame f = s.renderAndVerify("same camera, no edit");
    const std::uint64_t total = std::uint64_t(kWidth) * kHeight;
    auto count = [&](const InterpFrame& frame, auto&& pred) {
        std::uint64_t n = 0;
        for (const PixelInfo& p : frame.pixels) n += pred(p) ? 1 : 0;
        return n;
    };
    auto onMirror = [&](const PixelInfo& p) {
        return p.object >= 0 && s.scene().objects()[size_t(p.object)].name == "mirror" &&
               p.path == PixelPath::Slow;
    };
    const std::uint64_t sky =
        count(f, [](const PixelInfo& p) { return p.path == PixelPath::Background; });
    const std::uint64_t interpolated =
        f.paths[size_t(PixelPath::Interpolate)] + f.paths[size_t(PixelPath::Fast)];
    const std::uint64_t mirror = count(f, onMirror);  // traced, with a ray tree
    ASSERT_GT(sky, 0u);
    ASSERT_GT(interpolated, 0u);
    ASSERT_GT(mirror, 0u);

    const EditStats ambient = s.edit(replace("/settings/ambient", {0.2, 0.15, 0.1}));
    EXPECT_FALSE(ambient.reset);
    EXPECT_EQ(s.lastChange().kind(), "ambient");
    EXPECT_GT(ambient.alive, 0u);
    EXPECT_GT(ambient.reweighted, 0u);
    EXPECT_EQ(ambient.invalidated + ambient.reweighted, ambient.alive);
    // Kept: the sky, the interpolated pixels whose interpolant held, and the traced pixels
    // off the mirror.
    EXPECT_GT(ambient.pixelsKept,
              sky + interpolated / 2 + (total - sky - interpolated - mirror) / 2);
    EXPECT_LE(ambient.pixelsKept, total - mirror);
    const InterpFrame afterAmbient = s.renderAndVerify("ambient changed");
    EXPECT_EQ(afterAmbient.reusedPixels, ambient.pixelsKept);
    EXPECT_GT(afterAmbient.paths[size_t(PixelPath::Interpolate)] +
                  afterAmbient.paths[size_t(PixelPath::Fast)],
              interpolated / 2);
    EXPECT_EQ(afterAmbient.frame.rays.eye, total - afterAmbient.reusedPixels);
    expectTracedPixelsMatchBase(s, afterAmbient);

    const Color sky2{0.9, 0.4, 0.2};
    const EditStats background = s.edit(replace("/settings/background", {0.9, 0.4, 0.2}));
    EXPECT_FALSE(background.reset);
    EXPECT_EQ(s.lastChange().kind(), "background");
    // Kept: everything but the mirror pixels that see the sky in it.
    EXPECT_GE(background.pixelsKept, total - mirror);
    EXPECT_LT(background.pixelsKept, total);
    const InterpFrame afterBackground = s.renderAndVerify("background changed");
    EXPECT_EQ(afterBackground.reusedPixels, background.pixelsKept);
    EXPECT_EQ(afterBackground.frame.rays.eye, total - afterBackground.reusedPixels);
    expectTracedPixelsMatchBase(s, afterBackground);
    for (size_t p = 0; p < afterBackground.pixels.size(); ++p) {
        if (afterBackground.pixels[p].path == PixelPath::Background) {
            ASSERT_EQ(afterBackground.frame.image.pixels()[p], glm::vec3(sky2)) << "pixel " << p;
        }
    }

    // Both at once, with a light's colour: still within ε, and still no eye ray for the
    // pixels kept.
    const EditStats both = s.edit(Json::array(
        {{{"op", "replace"}, {"path", "/settings/ambient"}, {"value", {0.05, 0.05, 0.05}}},
         {{"op", "replace"}, {"path", "/settings/background"}, {"value", {0.5, 0.6, 0.8}}},
         {{"op", "replace"}, {"path", "/lights/0/color"}, {"value", {0.7, 0.7, 0.9}}}}));
    EXPECT_GT(both.pixelsKept, sky);
    const InterpFrame afterBoth = s.renderAndVerify("ambient, background and a light colour");
    EXPECT_EQ(afterBoth.frame.rays.eye, total - afterBoth.reusedPixels);
    expectTracedPixelsMatchBase(s, afterBoth);
}

// Found by review: a traced pixel's rest is its radiance less its lights' parts, and keeps
// rounding of the size they had. With a light at 10¹⁵ when the pixel was traced, the rest of
// a pixel lit by it is rounding of 10¹⁵·unit, and at 0.001 that was the whole pixel (ratio
// above 10⁴). Such a pixel, one with a ray tree, is rendered again (PixelRecord::scale); one
// without sums afresh (PixelRecord::rho).
TEST(PixelCache, APixelTracedUnderAFarColourIsRenderedAgain) {
    // With a ray tree, a traced pixel's rest is its radiance less its lights' parts, by
    // difference: traced under a lamp at 1e15, it holds rounding of that size, the whole
    // pixel once the lamp is at 0.001. Such pixels are rendered again.
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("plane.json", o, 160, 120);
    s.edit(Json::array(
        {{{"op", "add"}, {"path", "/settings/ambient"}, {"value", {0.01, 0.01, 0.01}}},
         {{"op", "add"}, {"path", "/lights/0/color"}, {"value", {1e15, 1e15, 1e15}}},
         {{"op", "add"}, {"path", "/materials/matte/reflect"}, {"value", {0.3, 0.3, 0.3}}}}));
    s.renderAndVerify("a lamp at 1e15, the plane reflecting");
    const EditStats dim = s.edit(replace("/lights/0/color", {0.001, 0.001, 0.001}));
    EXPECT_LT(dim.pixelsKept, std::uint64_t(160) * 120 / 2);
    s.renderAndVerify("the lamp at 0.001");
    // Traced at 0.001, its rest is small: 1e15 and back keeps it.
    s.edit(replace("/lights/0/color", {1e15, 1e15, 1e15}));
    s.renderAndVerify("the lamp at 1e15 again");
    const EditStats back = s.edit(replace("/lights/0/color", {0.001, 0.001, 0.001}));
    EXPECT_GT(back.pixelsKept, std::uint64_t(160) * 120 / 2);
    s.renderAndVerify("the lamp at 0.001 again");
}

TEST(PixelCache, APixelWithoutReflectionsSumsAfreshUnderAnyColours) {
    // Without a ray tree, a traced pixel keeps ρ_d, each light's diffuse weight and its
    // specular part, and sums them afresh: no colour it was traced under leaves rounding
    // behind. Found by the bound hunt through a retint, which moved the light parts in
    // floats: a floor turned black kept 2^-24 of its old parts, and a lamp then made 10^5
    // times brighter took that to 12× the bound; two retints of /250 each, to 5×.
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    o.epsilon = 0.001;
    Session s("plane.json", o, 160, 120);
    // "add" sets a key whether or not it is there (the canonical scene leaves defaults out).
    const auto set = [](const std::string& at, const Json& value) {
        return Json::array({{{"op", "add"}, {"path", at}, {"value", value}}});
    };
    s.edit(
        Json::array({{{"op", "add"}, {"path", "/lights/0/color"}, {"value", {1e15, 1e15, 1e15}}}}));
    s.renderAndVerify("a lamp at 1e15");
    const EditStats dim = s.edit(replace("/lights/0/color", {0.001, 0.001, 0.001}));
    EXPECT_GT(dim.pixelsKept, std::uint64_t(160) * 120 / 2);
    s.renderAndVerify("the lamp at 0.001");
    // Retints: nearly black in one channel, twice, then a lamp 10^7 times brighter.
    s.edit(set("/materials/matte/diffuse", {0.8, 0.8, 0.8 / 250}));
    s.renderAndVerify("blue /250");
    const EditStats tint = s.edit(set("/materials/matte/diffuse", {0.8, 0.8, 0.8 / 62500}));
    EXPECT_GT(tint.pixelsKept, std::uint64_t(160) * 120 / 2);
    s.renderAndVerify("blue /250 again");
    s.edit(replace("/lights/0/color", {1e4, 1e4, 1e4}));
    s.renderAndVerify("the lamp at 1e4");
    // The ambient from huge to tiny, the floor black, the ambient back.
    s.edit(
        Json::array({{{"op", "add"}, {"path", "/settings/ambient"}, {"value", {3e4, 3e4, 3e4}}}}));
    s.renderAndVerify("ambient 3e4");
    s.edit(set("/materials/matte/diffuse", {0.8, 2.5e-5, 0.0}));
    s.renderAndVerify("the floor nearly black");
    s.edit(set("/settings/ambient", {1e-3, 1e-3, 1e-3}));
    s.renderAndVerify("ambient 1e-3");
}

// A light added drops every interpolant too, and is shaded at the kept Local pixels as a
// moved one is; a light removed takes its part out of every traced pixel, those with ray
// trees included (their radiance is linear in each light's colour), with no ray at all.
// The records' light bits follow the lights to their new indices: an edit after them must
// still find the segments to each remaining light.
TEST(PixelCache, ALightAddedOrRemovedKeepsTheOtherLightsParts) {
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("shadows.json", o);  // lights: bulb, sun
    s.renderAndVerify("first frame");
    InterpFrame f = s.renderAndVerify("same camera, no edit");
    const std::uint64_t total = std::uint64_t(kWidth) * kHeight;
    const Json rim = {{"name", "rim"},
                      {"type", "point"},
                      {"position", {-2.0, 3.0, 3.0}},
                      {"color", {0.3, 0.25, 0.2}}};
    const Json fill = {{"name", "fill"},
                       {"type", "directional"},
                       {"direction", {-0.3, -1.0, 0.6}},
                       {"color", {0.2, 0.2, 0.2}}};
    auto add = [](const std::string& at, const Json& light) {
        return Json::array({{{"op", "add"}, {"path", at}, {"value", light}}});
    };
    auto remove = [](const std::string& at) {
        return Json::array({{{"op", "remove"}, {"path", at}}});
    };
    const Json under = {{"name", "under"},
                        {"type", "point"},
                        {"position", {0.0, -1.0, 0.0}},
                        {"color", {0.3, 0.3, 0.3}}};
    const Json canopy = {{"name", "canopy"},
                         {"material", "white"},
                         {"type", "box"},
                         {"min", {-2.6, 2.6, 2.4}},
                         {"max", {-1.4, 2.7, 3.6}}};
    const Json shade = {{"name", "shade"},
                        {"material", "white"},
                        {"type", "box"},
                        {"min", {0.3, 1.5, -0.4}},
                        {"max", {1.6, 1.55, 0.6}}};
    const Json bulb = s.doc().json()["lights"][0];
    enum class Expect { Relit, NoRays, Edit };
    struct Step {
        const char* what;
        Json patch;
        Expect expect;
    };
    const std::vector<Step> steps = {
        {"rim added at the end", add("/lights/-", rim), Expect::Relit},
        {"under added first: the others move up", add("/lights/0", under), Expect::Relit},
        {"under removed: the others move down", remove("/lights/0"), Expect::NoRays},
        // It shadows the floor by the mirror from the bulb (light 0 now, 1 before), seen
        // directly and in the mirror, and neither the mirror nor that floor from the other
        // lights. No light under the floor lights it, so the floor's records name the bulb,
        // the sun and the rim: only their bits at the lights' new indices find those pixels.
        {"shade over the floor by the mirror", add("/objects/-", shade), Expect::Edit},
        {"bulb removed: sun and rim move down", remove("/lights/0"), Expect::NoRays},
        // The same for the rim light (1 now, 2 before).
        {"canopy under the rim light", add("/objects/-", canopy), Expect::Edit},
        {"fill added first: sun and rim move up", add("/lights/0", fill), Expect::Relit},
        {"pillar grown", replace("/objects/8/max", {0.5, 2.0, 0.5}), Expect::Edit},
        {"sun removed from between", remove("/lights/1"), Expect::NoRays},
        {"fill and rim removed: no lights",
         Json::array({{{"op", "remove"}, {"path", "/lights/1"}},
                      {{"op", "remove"}, {"path", "/lights/0"}}}),
         Expect::NoRays},
        {"bulb back into a scene without lights", Json(), Expect::Relit},
    };
    for (const Step& step : steps) {
        SCOPED_TRACE(step.what);
        // (The canonical scene has no "lights" once the last one is gone.)
        const Json patch =
            step.patch.is_null() ? appendPatch(s.doc().json(), "/lights", bulb) : step.patch;
        const std::uint64_t interpolated =
            f.paths[size_t(PixelPath::Interpolate)] + f.paths[size_t(PixelPath::Fast)];
        std::uint64_t traced = 0;  // of frame f: Local or Tree records
        for (const PixelInfo& p : f.pixels) traced += p.path == PixelPath::Slow ? 1 : 0;
        const EditStats st = s.edit(patch);
        if (step.expect != Expect::Edit) {
            EXPECT_TRUE(s.lastChange().onlyLights);
            EXPECT_TRUE(st.reset);
            EXPECT_EQ(st.alive, st.invalidated);
            EXPECT_GT(st.pixelsKept, 0u);
        }
        f = s.renderAndVerify(step.what);
        // Every pixel not reused traced its eye ray; the reused ones traced none.
        EXPECT_EQ(f.frame.rays.eye, total - f.reusedPixels);
        if (step.expect == Expect::Relit) {
            EXPECT_GT(f.relitPixels, 0u);
            // The mirror's pixels have ray trees: a new light may reach any of their hits.
            EXPECT_LT(f.relitPixels, traced);
        }
        if (step.expect == Expect::NoRays) {
            // A removed light's part goes without a ray: every traced pixel is kept, the
            // mirror's too; only the interpolated ones are rendered again.
            EXPECT_EQ(f.relitPixels, 0u);
            EXPECT_EQ(st.pixelsKept, total - interpolated);
            EXPECT_EQ(f.reusedPixels, st.pixelsKept);
        }
        expectTracedPixelsMatchBase(s, f);
    }
}

// The studio turns the pixel cache off for the renderers of its coarser ε steps: off frees
// it (nothing is reused), on again starts it afresh from the next frame.
TEST(PixelCache, CanBeTurnedOffAndOnBetweenFrames) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/shadows.json");
    const Scene scene(doc.description());
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    InterpRenderer renderer(scene, o);
    const Camera camera(doc.description().camera, kWidth, kHeight);
    const std::uint64_t all = std::uint64_t(kWidth) * kHeight;
    renderer.render(camera, {});
    EXPECT_EQ(renderer.render(camera, {}).reusedPixels, all);
    renderer.setReusePixels(false);
    EXPECT_FALSE(renderer.options().reusePixels);
    EXPECT_EQ(renderer.render(camera, {}).reusedPixels, 0u);
    EXPECT_EQ(renderer.render(camera, {}).reusedPixels, 0u);
    renderer.setReusePixels(true);
    EXPECT_EQ(renderer.render(camera, {}).reusedPixels, 0u);
    const InterpFrame again = renderer.render(camera, {});
    EXPECT_EQ(again.reusedPixels, all);
    const VerifyResult v =
        verifyFrame(again.frame.image, renderBase(scene, camera, {}).image, o.epsilon);
    EXPECT_EQ(v.violations, 0u);
}

// Regression: a pixel whose interpolant an edit dropped must not take its old value when
// another pixel of the frame rebuilds that cell first (the museum's lamp, without
// re-weighting, dropped half of the interpolants; their rebuilt successors were valid and
// the pixel cache took the old radiance of the old ones: 79 974 violations at 600x450).
TEST(PixelCache, RebuiltInterpolantsAreNotMistakenForKeptOnes) {
    for (bool reweight : {false, true}) {
        InterpOptions o = smallImageOptions();
        o.reusePixels = true;
        o.reweightLights = reweight;
        Session s("museum.json", o, 200, 150);
        s.render();
        const EditStats st = s.edit(replace("/lights/1/color", {0.4, 0.2, 0.1}));
        EXPECT_GT(reweight ? st.reweighted : st.invalidated, 0u);
        const InterpFrame f = s.renderAndVerify(reweight ? "re-weighting" : "no re-weighting");
        EXPECT_GT(f.reusedPixels, 0u);
    }
}

}  // namespace
}  // namespace irt
