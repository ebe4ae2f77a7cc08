// SPDX-License-Identifier: MIT
// Editing with precise invalidation (SPEC 8): what diffScenes reports for each kind of
// edit, the segment tree against a brute-force search, and InterpRenderer::applyEdit —
// every frame after an edit within ε of a fresh base render of the edited scene (zero
// violations), interpolants the edit cannot reach kept, light colour edits re-weighted.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "edit/scene_change.h"
#include "edit/scene_document.h"
#include "interp/interp_renderer.h"
#include "interp/segment_tree.h"
#include "interp/verify.h"
#include "interp_test_util.h"

namespace irt {
namespace {

constexpr int kWidth = 96, kHeight = 72;

/// A document and its built scene, edited by patches; the renderer follows with applyEdit.
class Session {
public:
    explicit Session(const std::string& file, InterpOptions options = smallImageOptions(),
                     int width = kWidth, int height = kHeight)
        : doc_(SceneDocument::load(IRT_SOURCE_DIR "/scenes/" + file)),
          scene_(std::make_unique<Scene>(doc_.description())),
          renderer_(*scene_, options),
          width_(width),
          height_(height) {}

    /// Applies `patch` and moves the renderer onto the result.
    EditStats edit(const Json& patch) {
        const SceneDescription before = doc_.description();
        const Json beforeJson = doc_.json();
        doc_.apply(patch);
        auto next = std::make_unique<Scene>(doc_.description());
        lastChange_ =
            diffScenes(beforeJson, before, *scene_, doc_.json(), doc_.description(), *next);
        // The JSON overload and the description-only one agree.
        EXPECT_EQ(diffScenes(before, *scene_, doc_.description(), *next).kind(),
                  lastChange_.kind());
        const EditStats st = renderer_.applyEdit(*next, lastChange_);
        scene_ = std::move(next);  // the old scene may go once applyEdit returns
        return st;
    }
    /// Renders the document's camera and checks it against a fresh base render.
    InterpFrame renderAndVerify(const char* what) {
        const Camera camera(doc_.description().camera, width_, height_);
        InterpFrame f = renderer_.render(camera, {});
        const FrameResult base = renderBase(*scene_, camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, renderer_.options().epsilon);
        EXPECT_EQ(v.violations, 0u) << what << ": max ratio " << v.maxRatio;
        return f;
    }
    const SceneChange& lastChange() const { return lastChange_; }
    const Scene& scene() const { return *scene_; }
    const SceneDocument& doc() const { return doc_; }

private:
    SceneDocument doc_;
    std::unique_ptr<Scene> scene_;
    InterpRenderer renderer_;
    int width_, height_;
    SceneChange lastChange_;
};

Json replace(const std::string& path, const Json& value) {
    return Json::array({{{"op", "replace"}, {"path", path}, {"value", value}}});
}

/// shadows.json: deletes the mirror (objects[1]).
Json removeMirror() {
    return Json::array({{{"op", "remove"}, {"path", "/objects/1"}}});
}

/// shadows.json: adds a red box in the bulb's light.
Json addNewcomer() {
    const Json box = {{"name", "newcomer"},
                      {"material", "red"},
                      {"type", "box"},
                      {"min", {0.8, 0.0, 0.8}},
                      {"max", {1.2, 0.6, 1.2}}};
    return Json::array({{{"op", "add"}, {"path", "/objects/-"}, {"value", box}}});
}

TEST(SceneChange, TellsEachKindOfEditApart) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/shadows.json");
    const SceneDescription a = doc.description();
    const Scene sa(a);
    auto diff = [&](const Json& patch) {
        SceneDocument d = doc;
        d.apply(patch);
        const Scene sb(d.description());
        return diffScenes(a, sa, d.description(), sb);
    };
    const SceneChange camera = diff(replace("/camera/eye", {0.0, 3.5, 6.0}));
    EXPECT_FALSE(camera.any());
    const SceneChange material = diff(replace("/materials/red/diffuse", {0.1, 0.6, 0.1}));
    EXPECT_TRUE(material.any());
    EXPECT_EQ(material.materialsChanged, 1);
    EXPECT_TRUE(material.regions.empty());
    // The red cone, the red pebble and the table's red top; not the floor.
    EXPECT_EQ(std::count(material.shadingChanged.begin(), material.shadingChanged.end(), true), 3);
    EXPECT_FALSE(material.shadingChanged[0]);
    const SceneChange colour = diff(replace("/lights/0/color", {0.9, 0.2, 0.2}));
    EXPECT_FALSE(colour.resetsEverything());
    EXPECT_EQ(colour.lights[0], SceneChange::LightChange::Power);
    EXPECT_EQ(colour.lights[1], SceneChange::LightChange::None);
    const SceneChange moved = diff(replace("/lights/0/position", {-1.0, 3.0, 2.0}));
    EXPECT_TRUE(moved.resetsEverything());
    const SceneChange removed = diff(removeMirror());
    EXPECT_EQ(removed.objectsDeleted, 1);
    EXPECT_EQ(removed.objectMap[1], -1);
    EXPECT_EQ(removed.objectMap[0], 0);
    EXPECT_EQ(removed.objectMap[2], 1);  // shifted down, unchanged
    EXPECT_EQ(removed.regions.size(), 1u);
    const SceneChange box = diff(replace("/objects/8/max", {0.5, 1.5, 0.5}));
    EXPECT_EQ(box.objectsChanged, 1);
    EXPECT_EQ(box.regions.size(), 2u);  // old and new bounds
    EXPECT_EQ(box.kind(), "object changed");
}

TEST(SceneChange, ACsgLeafEditChangesOnlyThatLeafsBoxes) {
    SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/csg.json");
    const SceneDescription a = doc.description();
    const Scene sa(a);
    auto diff = [&](const Json& patch, std::unique_ptr<Scene>* edited) {
        SceneDocument d = doc;
        d.apply(patch);
        *edited = std::make_unique<Scene>(d.description());
        return diffScenes(a, sa, d.description(), **edited);
    };
    auto contains = [](const Bounds3& outer, const Bounds3& inner) {  // up to the padding
        return glm::all(glm::lessThanEqual(outer.lo - 1e-6, inner.lo)) &&
               glm::all(glm::greaterThanEqual(outer.hi + 1e-6, inner.hi));
    };
    auto volume = [](const Bounds3& b) {
        const Vec3 d = b.hi - b.lo;
        return d.x * d.y * d.z;
    };
    // The capsule (object 4) is a union of a cylinder and two spheres: grow one sphere.
    std::unique_ptr<Scene> sb;
    const SceneChange leaf = diff(replace("/objects/4/children/1/radius", 0.45), &sb);
    EXPECT_EQ(leaf.objectsChanged, 1);
    EXPECT_EQ(leaf.objectMap[4], -1);  // still changed: what it cached goes
    ASSERT_EQ(leaf.regions.size(), 2u);
    // The sphere's old and new boxes, within the capsule's: a fraction of its volume.
    Bounds3 hull = sa.objects()[4].bounds();
    hull.extend(sb->objects()[4].bounds());
    const Bounds3 was = std::get<CsgTree>(sa.objects()[4].geometry).leaf(1).worldBounds();
    const Bounds3 is = std::get<CsgTree>(sb->objects()[4].geometry).leaf(1).worldBounds();
    EXPECT_TRUE(contains(leaf.regions[0], was));
    EXPECT_TRUE(contains(leaf.regions[1], is));
    for (const Bounds3& r : leaf.regions) {
        EXPECT_TRUE(contains(hull, r));
        EXPECT_LT(volume(r), 0.5 * volume(hull));
    }
    EXPECT_EQ(leaf.kind(), "object changed");

    // Anything but a leaf: an operation, an inner transform, an operand removed. The
    // regions are the whole object's boxes.
    for (const Json& patch :
         {replace("/objects/5/type", "union"),
          replace("/objects/2/transform/rotate_deg", {0.0, 60.0, 0.0}),
          Json::array({{{"op", "remove"}, {"path", "/objects/4/children/1"}}})}) {
        SCOPED_TRACE(patch.dump());
        const SceneChange whole = diff(patch, &sb);
        EXPECT_EQ(whole.objectsChanged, 1);
        ASSERT_EQ(whole.regions.size(), 2u);
        int object = -1;
        for (int i = 0; i < int(sa.objects().size()); ++i)
            if (whole.objectMap[size_t(i)] < 0)
                object = i;
        ASSERT_GE(object, 0);
        EXPECT_TRUE(contains(whole.regions[0], sa.objects()[size_t(object)].bounds()));
        EXPECT_TRUE(contains(whole.regions[1], sb->objects()[size_t(object)].bounds()));
    }
}

TEST(SegmentTree, FindsWhatBruteForceFinds) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-10.0, 10.0), size(0.0, 2.0), dir(-1.0, 1.0);
    auto randomBox = [&] {
        const Vec3 lo(u(rng), u(rng), u(rng));
        return Bounds3(lo, lo + Vec3(size(rng), size(rng), size(rng)));
    };
    std::vector<RaySegment> segments;
    for (int i = 0; i < 600; ++i) {
        const int kind = i % 3;
        if (kind == 0)
            segments.push_back(RaySegment::between(randomBox(), randomBox()));
        else if (kind == 1)
            segments.push_back(RaySegment::toPoint(randomBox(), {u(rng), u(rng), u(rng)}));
        else {
            const Vec3 d = glm::normalize(Vec3(dir(rng), dir(rng), dir(rng)));
            segments.push_back(RaySegment::sweep(randomBox(), Bounds3(d, d)));
        }
    }
    SegmentTree tree;
    // Three batches of different sizes, merged by the counter rule.
    for (auto [first, last] : {std::pair{0, 300}, std::pair{300, 450}, std::pair{450, 600}}) {
        std::vector<SegmentTree::Item> items;
        for (int i = first; i < last; ++i)
            items.push_back(
                {segments[i].bounds(), segments[i].from.center(), std::uint32_t(i), 0, 0});
        tree.add(std::move(items));
    }
    EXPECT_EQ(tree.size(), 600u);
    EXPECT_GE(tree.batchCount(), 1u);
    for (int q = 0; q < 200; ++q) {
        const Bounds3 box = randomBox();
        std::vector<bool> found(segments.size(), false);
        tree.query(box, [&](const SegmentTree::Item& it) {
            if (segments[it.entry].mayIntersect(box))
                found[it.entry] = true;
        });
        for (size_t i = 0; i < segments.size(); ++i)
            EXPECT_EQ(found[i], segments[i].mayIntersect(box))
                << "segment " << i << ", query " << q;
    }
}

TEST(RaySegment, SweepReachesFarBoxesAheadOnly) {
    const Bounds3 from(Vec3(0.0), Vec3(1.0));
    const RaySegment s = RaySegment::sweep(from, Bounds3(Vec3(1, 0, 0), Vec3(1, 0, 0)));
    EXPECT_TRUE(s.mayIntersect(Bounds3(Vec3(1000, 0.2, 0.2), Vec3(1001, 0.4, 0.4))));
    EXPECT_FALSE(s.mayIntersect(Bounds3(Vec3(-1001, 0.2, 0.2), Vec3(-1000, 0.4, 0.4))));
    EXPECT_FALSE(s.mayIntersect(Bounds3(Vec3(1000, 5, 5), Vec3(1001, 6, 6))));
    EXPECT_TRUE(s.mayIntersect(Bounds3(Vec3(0.5, 0.5, 0.5), Vec3(0.6, 0.6, 0.6))));
}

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

}  // namespace
}  // namespace irt

namespace irt {
namespace {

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

    const EditStats moved = s.edit(replace("/lights/0/position", {0.0, 1.5, -1.5}));
    EXPECT_EQ(moved.pixelsKept, 0u);
    const InterpFrame afterMove = s.renderAndVerify("light moved");
    EXPECT_EQ(afterMove.reusedPixels, 0u);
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
// pixel to the new ρ_d at its hit instead of tracing it again. That is exact, so every
// traced pixel after the edit matches a fresh base render up to float rounding; a specular
// change is not linear that way, and its traced pixels are redone.
TEST(PixelCache, ADiffuseEditMovesTracedPixelsToTheNewReflectance) {
    InterpOptions o = smallImageOptions();
    o.reusePixels = true;
    Session s("textures.json", o);  // ambient, checkers, images, a shiny textured box
    s.renderAndVerify("first frame");
    InterpFrame f = s.renderAndVerify("same camera, no edit");
    const std::uint64_t total = std::uint64_t(kWidth) * kHeight;
    enum class Expect { Retinted, Redone, Unchecked };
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
        {"ball's specular", replace("/materials/ball/specular", {0.1, 0.1, 0.1}), Expect::Redone},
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
        if (step.expect == Expect::Retinted) {
            EXPECT_EQ(st.pixelsKept, total - interpolated);
        }
        if (step.expect == Expect::Redone) {
            EXPECT_EQ(st.pixelsKept, total - interpolated - traced);
        }
        f = s.renderAndVerify(step.what);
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
}

// A textured interpolant looks its texture up after interpolation, and its W and S do not
// depend on ρ_d: after an edit of the diffuse colour or the texture alone it is bounded
// again (retint) and kept where the bound still holds, dropped where it does not, and its
// pixels are interpolated again. Every frame stays within ε of base.
TEST(InterpEdit, ARhoDEditBoundsTexturedInterpolantsAgain) {
    for (bool reusePixels : {true, false}) {
        SCOPED_TRACE(reusePixels ? "pixel cache" : "no pixel cache");
        SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/textures.json");
        auto scene = std::make_unique<Scene>(doc.description());
        InterpOptions o = smallImageOptions();
        o.reusePixels = reusePixels;
        InterpRenderer renderer(*scene, o);
        const Camera camera(doc.description().camera, 320, 240);
        renderer.render(camera, {});
        const InterpFrame before = renderer.render(camera, {});
        int step = 0;
        // Checker colours of about the same contrast, a tint, then black and white checks:
        // the dark check's radiance is near 0 and the relative bounds mostly fail.
        for (const Json& patch : {replace("/textures/floor_checker/checker/colors",
                                          {{0.7, 0.8, 0.9}, {0.35, 0.3, 0.3}}),
                                  replace("/materials/floor/diffuse", {0.4, 0.6, 0.9}),
                                  replace("/textures/floor_checker/checker/colors",
                                          {{1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}})}) {
            SCOPED_TRACE(patch.dump());
            const SceneDescription was = doc.description();
            const Json wasJson = doc.json();
            doc.apply(patch);
            auto next = std::make_unique<Scene>(doc.description());
            const SceneChange change =
                diffScenes(wasJson, was, *scene, doc.json(), doc.description(), *next);
            EXPECT_TRUE(std::count(change.diffuseOnly.begin(), change.diffuseOnly.end(), true) > 0);
            const EditStats st = renderer.applyEdit(*next, change);
            if (++step < 3) {
                EXPECT_GT(st.retinted, 0u);
            } else {
                EXPECT_GT(st.invalidated, 2 * st.retinted) << st.retinted << " retinted";
            }
            scene = std::move(next);
            const InterpFrame after = renderer.render(camera, {});
            const FrameResult base = renderBase(*scene, camera, {});
            const VerifyResult v = verifyFrame(after.frame.image, base.image, o.epsilon);
            EXPECT_EQ(v.violations, 0u) << "max ratio " << v.maxRatio;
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

namespace irt {
namespace {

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
        SceneDocument doc = SceneDocument::load(IRT_SOURCE_DIR "/scenes/museum.json");
        auto scene = std::make_unique<Scene>(doc.description());
        InterpRenderer r(*scene, o);
        const Camera camera(doc.description().camera, 200, 150);
        r.render(camera, {});
        const SceneDescription before = doc.description();
        const Json beforeJson = doc.json();
        doc.apply(replace("/lights/1/color", {0.4, 0.2, 0.1}));
        auto next = std::make_unique<Scene>(doc.description());
        const EditStats st = r.applyEdit(
            *next, diffScenes(beforeJson, before, *scene, doc.json(), doc.description(), *next));
        scene = std::move(next);
        EXPECT_GT(reweight ? st.reweighted : st.invalidated, 0u);
        const InterpFrame f = r.render(camera, {});
        EXPECT_GT(f.reusedPixels, 0u);
        const FrameResult base = renderBase(*scene, camera, {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, o.epsilon);
        EXPECT_EQ(v.violations, 0u) << "re-weighting " << reweight << ", max ratio " << v.maxRatio;
    }
}

}  // namespace
}  // namespace irt
