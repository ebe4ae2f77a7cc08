// SPDX-License-Identifier: MIT
// Editing with precise invalidation (SPEC 8), InterpRenderer::applyEdit: every frame after
// an edit within ε of a fresh base render of the edited scene (zero violations),
// interpolants the edit cannot reach kept, light colour edits re-weighted, and textured
// interpolants bounded again after a ρ_d or light colour edit.
#include <algorithm>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "edit/scene_change.h"
#include "edit/scene_document.h"
#include "edit_test_util.h"
#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "interp_test_util.h"

namespace irt {
namespace {

using testing::addNewcomer;
using testing::removeMirror;
using testing::replace;
using testing::Session;

TEST(ApplyEdit, MaterialEditKeepsWhatItCannotReach) {
    Session s("shadows.json");
    s.renderAndVerify("first frame");
    const EditStats st = s.edit(replace("/materials/red/diffuse", {0.1, 0.6, 0.1}));
    EXPECT_GT(st.alive, 0u);
    EXPECT_LT(st.invalidated, st.alive);
    EXPECT_EQ(st.treesDropped, 0u);
    s.renderAndVerify("after a material edit");
}

TEST(ApplyEdit, LightColourEditsAreReweighted) {
    Session s("shadows.json");
    s.renderAndVerify("first frame");
    const EditStats st = s.edit(replace("/lights/0/color", {0.9, 0.3, 0.1}));
    EXPECT_GT(st.reweighted, 0u);
    const InterpFrame f = s.renderAndVerify("after a light colour edit");
    // Darker, then brighter again, then off: every re-weighted frame stays within ε.
    s.edit(replace("/lights/0/color", {0.05, 0.05, 0.05}));
    s.renderAndVerify("dimmed");
    s.edit(replace("/lights/0/color", {1.5, 1.4, 1.2}));
    s.renderAndVerify("brightened");
    s.edit(replace("/lights/1/color", {0.0, 0.0, 0.0}));
    s.renderAndVerify("sun off");
    EXPECT_GT(f.paths[size_t(PixelPath::Interpolate)] + f.paths[size_t(PixelPath::Fast)], 0u);

    InterpOptions o = smallImageOptions();
    o.reweightLights = false;
    Session plain("shadows.json", o);
    plain.renderAndVerify("first frame, no re-weighting");
    const EditStats p = plain.edit(replace("/lights/0/color", {0.9, 0.3, 0.1}));
    EXPECT_EQ(p.reweighted, 0u);
    EXPECT_GT(p.invalidated, 0u);
    plain.renderAndVerify("after a light colour edit, no re-weighting");
}

TEST(ApplyEdit, StaleRadianceIsNeverShown) {
    Session s("shadows.json");
    s.renderAndVerify("first frame");
    // The pillar grows: it now shadows more of the floor.
    s.edit(replace("/objects/8/max", {0.5, 2.0, 0.5}));
    s.renderAndVerify("pillar grown");
    // The mirror goes: its reflection of the room must go too.
    const EditStats del = s.edit(removeMirror());
    EXPECT_EQ(del.treesDropped, 1u);
    s.renderAndVerify("mirror deleted");
    // A new box in the bulb's light.
    s.edit(addNewcomer());
    s.renderAndVerify("box added");
    // The bulb moves behind the pillar: everything is redone.
    const EditStats moved = s.edit(replace("/lights/0/position", {0.0, 1.5, -1.5}));
    EXPECT_TRUE(moved.reset);
    s.renderAndVerify("bulb behind the pillar");
    // The camera moves: no edit at all, and the frame still verifies.
    Json cam = replace("/camera/eye", {1.0, 2.5, 6.0});
    const EditStats none = s.edit(cam);
    EXPECT_EQ(none.invalidated, 0u);
    s.renderAndVerify("camera moved");
}

// A new background reaches only the interpolants whose ray trees have a ray that leaves the
// scene. (A new ambient colour reaches every one: the next test.)
TEST(ApplyEdit, ABackgroundEditKeepsTheInterpolantsThatNeverSawIt) {
    // A reflecting floor under the sky: every interpolant's reflected bundle leaves the scene.
    Session sky("plane.json");
    sky.edit(Json::array(
        {{{"op", "add"}, {"path", "/materials/matte/reflect"}, {"value", {0.4, 0.4, 0.4}}},
         {{"op", "add"}, {"path", "/settings/background"}, {"value", {0.3, 0.4, 0.6}}}}));
    sky.renderAndVerify("a reflecting floor");
    const EditStats seen = sky.edit(replace("/settings/background", {0.9, 0.4, 0.2}));
    EXPECT_FALSE(seen.reset);
    EXPECT_GT(seen.alive, 0u);
    EXPECT_EQ(seen.invalidated, seen.alive);
    sky.renderAndVerify("a reflecting floor, the sky changed");

    // A closed room: no bounded interpolant's ray leaves it.
    Session s("shadows.json");
    s.renderAndVerify("first frame");
    const EditStats background = s.edit(replace("/settings/background", {0.9, 0.4, 0.2}));
    EXPECT_FALSE(background.reset);
    EXPECT_GT(background.alive, 0u);
    EXPECT_EQ(background.invalidated, 0u);
    s.renderAndVerify("background changed");
}

// Radiance is linear in the ambient colour a: every hit adds a ⊙ ρ_d, carried through the
// tree's reflectances, the same at every ray of a cell. A new ambient colour re-weights
// every interpolant (a textured root's own ambient term is in its W), keeps it where the
// bound still holds, and drops it where it does not; without re-weighting, it drops them
// all. Every frame stays within ε of base.
TEST(ApplyEdit, AnAmbientEditReweightsEveryInterpolant) {
    for (const char* file : {"shadows.json", "textures.json", "attack_mirror_glass.json"}) {
        SCOPED_TRACE(file);
        Session s(file);
        s.renderAndVerify("first frame");
        std::uint64_t reweighted = 0;
        for (const Vec3& a : {Vec3(0.2, 0.15, 0.1), Vec3(0.6, 0.6, 0.7), Vec3(0.0), Vec3(0.03)}) {
            const EditStats st = s.edit(Json::array(
                {{{"op", "add"}, {"path", "/settings/ambient"}, {"value", {a.x, a.y, a.z}}}}));
            EXPECT_FALSE(st.reset);
            EXPECT_EQ(s.lastChange().kind(), "ambient");
            EXPECT_GT(st.alive, 0u);
            EXPECT_EQ(st.invalidated + st.reweighted, st.alive);
            reweighted += st.reweighted;
            s.renderAndVerify("ambient changed");
        }
        EXPECT_GT(reweighted, 0u);
    }
    {
        // A reflecting floor under a lit ceiling: the interpolants' ray trees reach the
        // ceiling, whose ambient term comes through the floor's reflectance.
        Session s("plane.json", smallImageOptions(), 160, 120);
        s.edit(Json::array(
            {{{"op", "add"}, {"path", "/materials/matte/reflect"}, {"value", {0.4, 0.4, 0.4}}},
             {{"op", "add"}, {"path", "/materials/sky"}, {"value", {{"diffuse", {0.6, 0.7, 0.9}}}}},
             {{"op", "add"},
              {"path", "/objects/-"},
              {"value",
               {{"name", "ceiling"},
                {"material", "sky"},
                {"type", "polygon"},
                {"vertices",
                 {{-1000, 30, -1000}, {1000, 30, -1000}, {1000, 30, 1000}, {-1000, 30, 1000}}}}}},
             {{"op", "add"}, {"path", "/settings/ambient"}, {"value", {0.1, 0.1, 0.1}}}}));
        s.renderAndVerify("a reflecting floor under a ceiling");
        const EditStats st = s.edit(replace("/settings/ambient", {0.6, 0.6, 0.6}));
        EXPECT_GT(st.reweighted, 0u);
        EXPECT_EQ(st.invalidated + st.reweighted, st.alive);
        s.renderAndVerify("a reflecting floor under a ceiling, ambient changed");
    }
    InterpOptions o = smallImageOptions();
    o.reweightLights = false;
    Session plain("shadows.json", o);
    plain.renderAndVerify("first frame, no re-weighting");
    const EditStats st = plain.edit(replace("/settings/ambient", {0.2, 0.15, 0.1}));
    EXPECT_EQ(st.reweighted, 0u);
    EXPECT_EQ(st.invalidated, st.alive);
    plain.renderAndVerify("ambient changed, no re-weighting");
}

// Found by review: each re-weighting moves the samples by a rounding of their size then.
// Taken up to 10¹⁴ and back, the rounding left was larger than the bound at the old
// size (ratio 17.9), and only the last step's was charged. The split's debt keeps it all:
// the interpolants are dropped on the way back. The same for a light: its colour at 10¹⁵
// when the samples were traced, then 0.001. (Base frames of both stay within ε.)
TEST(ApplyEdit, RoundingFromAFarColourIsChargedOnTheWayBack) {
    for (const char* path : {"/settings/ambient", "/lights/0/color"}) {
        SCOPED_TRACE(path);
        Session s("plane.json", smallImageOptions(), 160, 120);
        const bool light = std::string(path) == "/lights/0/color";
        s.edit(Json::array(
            {{{"op", "add"}, {"path", "/settings/ambient"}, {"value", {0.01, 0.01, 0.01}}},
             {{"op", "add"},
              {"path", "/lights/0/color"},
              {"value", light ? Json{1e15, 1e15, 1e15} : Json{0.001, 0.001, 0.001}}}}));
        s.renderAndVerify("first frame");
        const std::vector<double> steps =
            light ? std::vector<double>{0.001} : std::vector<double>{1.2345678e14, 1.1e12, 0.0123};
        std::uint64_t reweighted = 0;
        for (const double v : steps) {
            reweighted +=
                s.edit(Json::array({{{"op", "add"}, {"path", path}, {"value", {v, v, v}}}}))
                    .reweighted;
            s.renderAndVerify(("to " + std::to_string(v)).c_str());
        }
        if (!light) {
            EXPECT_GT(reweighted, 0u);  // on the way up
        }
    }
}

// A textured interpolant looks its texture up after interpolation, and its W and S do not
// depend on ρ_d: after an edit of the diffuse colour or the texture alone it is bounded
// again (retint) and kept where the bound still holds, dropped where it does not, and its
// pixels are interpolated again. Every frame stays within ε of base.
TEST(InterpEdit, ARhoDEditBoundsTexturedInterpolantsAgain) {
    for (bool reusePixels : {true, false}) {
        SCOPED_TRACE(reusePixels ? "pixel cache" : "no pixel cache");
        InterpOptions o = smallImageOptions();
        o.reusePixels = reusePixels;
        Session s("textures.json", o, 320, 240);
        s.render();
        s.render();
        int step = 0;
        // Checker colours of about the same contrast, a tint, then black and white checks:
        // the dark check's radiance is near 0 and the relative bounds mostly fail.
        for (const Json& patch : {replace("/textures/floor_checker/checker/colors",
                                          {{0.7, 0.8, 0.9}, {0.35, 0.3, 0.3}}),
                                  replace("/materials/floor/diffuse", {0.4, 0.6, 0.9}),
                                  replace("/textures/floor_checker/checker/colors",
                                          {{1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}})}) {
            SCOPED_TRACE(patch.dump());
            const EditStats st = s.edit(patch);
            const std::vector<bool>& diffuseOnly = s.lastChange().diffuseOnly;
            EXPECT_TRUE(std::count(diffuseOnly.begin(), diffuseOnly.end(), true) > 0);
            if (++step < 3) {
                EXPECT_GT(st.retinted, 0u);
            } else {
                EXPECT_GT(st.invalidated, 2 * st.retinted) << st.retinted << " retinted";
            }
            s.renderAndVerify("after the edit");
        }
    }
}

// A textured interpolant splits its W and its S by light too: a light colour edit re-weights
// both and bounds it again, rather than dropping it. textures.json is textured almost
// everywhere (checkers across edges, images, shiny images), so before the split a light
// colour edit dropped most of what it reached. Every frame stays within ε of base.
TEST(InterpEdit, ALightColourEditReweightsTexturedInterpolants) {
    for (bool reusePixels : {false, true}) {
        SCOPED_TRACE(reusePixels ? "pixel cache" : "no pixel cache");
        InterpOptions o = smallImageOptions();
        o.reusePixels = reusePixels;
        Session s("textures.json", o, 320, 240);
        auto interpolated = [](const InterpFrame& f) {
            return f.paths[size_t(PixelPath::Interpolate)] + f.paths[size_t(PixelPath::Fast)];
        };
        s.renderAndVerify("first frame");
        const std::uint64_t before = interpolated(s.renderAndVerify("again"));
        // Warmer, then the sky darker and bluer, then the key light back.
        for (const Json& patch : {replace("/lights/0/color", {0.9, 0.5, 0.2}),
                                  replace("/lights/1/color", {0.1, 0.15, 0.4}),
                                  replace("/lights/0/color", {0.6, 0.6, 0.6})}) {
            SCOPED_TRACE(patch.dump());
            const EditStats st = s.edit(patch);
            EXPECT_GT(st.reweighted, 0u);
            EXPECT_LT(20 * st.invalidated, st.reweighted) << st.invalidated << " dropped";
            const InterpFrame after = s.renderAndVerify("after the edit");
            if (!reusePixels) {  // the kept interpolants serve about the same pixels
                EXPECT_GT(10 * interpolated(after), 9 * before)
                    << interpolated(after) << " vs " << before;
            }
        }
    }
}

}  // namespace
}  // namespace irt
