// SPDX-License-Identifier: MIT
//
// Edit scripts (core/edit/edit_script.h) and their incremental replay (SPEC 8): one
// InterpRenderer kept across the steps of a script through applyEdit gives, after every
// step, an image within ε of a fresh InterpRenderer of the edited scene and within ε of
// the base tracer, on the stale-radiance scene (scenes/edit_stale.json). Each edit is
// checked to be visible (the old scene's image is over ε from the new one's), so stale
// radiance would show. And the script reader's errors name the file, the step and where.
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "edit/edit_script.h"
#include "edit/scene_change.h"
#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "interp_test_util.h"
#include "render/camera.h"
#include "render/scene.h"
#include "util/error.h"

namespace irt {
namespace {

namespace fs = std::filesystem;

const fs::path kStaleScene = fs::path(IRT_SOURCE_DIR) / "scenes" / "edit_stale.json";

/// A few steps of every kind on edit_stale.json; objects: 0 floor, 1 mirror, 2 ball,
/// 3 caster, 4 screen; lights: 0 key, 1 fill.
constexpr const char* kScript = R"({"steps": [
  {"name": "caster into the key light's shaft", "patch": [
    {"op": "replace", "path": "/objects/3/transform/translate", "value": [0.9, 1.2, 1.2]}]},
  {"name": "closer", "camera": {"eye": [1.8, 2.2, 4.2], "target": [0.3, 0.0, 0.3]}},
  {"name": "key light colour", "patch": [
    {"op": "replace", "path": "/lights/0/color", "value": [0.8, 0.4, 0.25]}]},
  {"name": "ball material", "patch": [
    {"op": "replace", "path": "/materials/red/diffuse", "value": [0.1, 0.6, 0.15]}]},
  {"name": "face the mirror", "camera": {"eye": [1.5, 1.6, 3.5], "target": [-0.5, 0.8, -2.5]}},
  {"name": "mirror deleted", "patch": [{"op": "remove", "path": "/objects/1"}]},
  {"name": "ball added", "patch": [{"op": "add", "path": "/objects/-", "value":
    {"name": "ball2", "material": "blue", "type": "sphere", "center": [0.6, 0.35, 0.6], "radius": 0.35}}]},
  {"name": "fill light behind the screen", "patch": [
    {"op": "replace", "path": "/lights/1/position", "value": [3.4, 1.0, -0.7]}]}
]})";

// Large enough that cells pass the cost model (at 64x48 the first frames interpolate nothing).
constexpr int kWidth = 96, kHeight = 72;

/// ε, and whether light colour edits re-weight (else they drop what sees the light).
struct ReplayCase {
    double epsilon;
    bool reweight;
};

class EditReplay : public testing::TestWithParam<ReplayCase> {};

TEST_P(EditReplay, IncrementalMatchesFreshAndBaseAfterEveryStep) {
    const double epsilon = GetParam().epsilon;
    SceneDocument doc = SceneDocument::load(kStaleScene);
    const EditScript script = parseEditScript(kScript, "inline.json");
    ASSERT_EQ(script.steps.size(), 8u);

    std::shared_ptr<const SceneDescription> desc = doc.snapshot();
    std::unique_ptr<Scene> scene = std::make_unique<Scene>(*desc);
    InterpOptions io = smallImageOptions();
    io.epsilon = epsilon;
    io.reweightLights = GetParam().reweight;
    InterpRenderer renderer(*scene, io);
    RenderOptions ro;

    std::uint64_t kept = 0, interpolated = 0;
    for (std::size_t k = 0; k <= script.steps.size(); ++k) {
        SCOPED_TRACE(k == 0 ? std::string("frame 0 (load)") : stepLabel(script, k - 1));
        std::unique_ptr<Scene> old;  // kept to check that the edit shows
        if (k > 0) {
            const EditStep& step = script.steps[k - 1];
            const AppliedEdit applied = applyEditStep(doc, script, k - 1);
            ASSERT_FALSE(applied.empty());
            EXPECT_EQ(applied.cameraOnly, step.kind == EditStep::Kind::Camera);
            if (step.kind == EditStep::Kind::Patch) {
                std::shared_ptr<const SceneDescription> next = doc.snapshot();
                auto nextScene = std::make_unique<Scene>(*next);
                const SceneChange change = diffScenes(*desc, *scene, *next, *nextScene);
                ASSERT_TRUE(change.any());
                const EditStats stats = renderer.applyEdit(*nextScene, change);
                EXPECT_LE(stats.invalidated, stats.alive);
                EXPECT_LE(stats.reweighted, stats.alive);
                kept += stats.alive - stats.invalidated;
                old = std::move(scene);
                scene = std::move(nextScene);
                desc = std::move(next);
            }
        }
        const Camera camera(doc.description().camera, kWidth, kHeight);
        const InterpFrame incremental = renderer.render(camera, ro);
        InterpRenderer freshRenderer(*scene, io);
        const InterpFrame fresh = freshRenderer.render(camera, ro);
        const FrameResult base = renderBase(*scene, camera, ro);
        if (old) {
            const FrameResult before = renderBase(*old, camera, ro);
            EXPECT_GT(verifyFrame(before.image, base.image, epsilon).violations, 0u)
                << "the edit does not show at this camera: it could not catch stale radiance";
        }
        const VerifyResult vsBase = verifyFrame(incremental.frame.image, base.image, epsilon);
        EXPECT_EQ(vsBase.violations, 0u) << "max ratio " << vsBase.maxRatio;
        const VerifyResult vsFresh =
            verifyFrame(incremental.frame.image, fresh.frame.image, epsilon);
        EXPECT_EQ(vsFresh.violations, 0u) << "max ratio " << vsFresh.maxRatio;
        EXPECT_EQ(verifyFrame(fresh.frame.image, base.image, epsilon).violations, 0u);
        interpolated += incremental.paths[size_t(PixelPath::Interpolate)];
    }
    // The replay really kept interpolants across edits and interpolated with them.
    EXPECT_GT(kept, 0u);
    EXPECT_GT(interpolated, 0u);
}

INSTANTIATE_TEST_SUITE_P(Cases, EditReplay,
                         testing::Values(ReplayCase{0.1, true}, ReplayCase{0.5, true},
                                         ReplayCase{0.1, false}),
                         [](const testing::TestParamInfo<ReplayCase>& c) {
                             return std::string(c.param.epsilon < 0.2 ? "eps0_1" : "eps0_5") +
                                    (c.param.reweight ? "_reweight" : "_drop");
                         });

TEST(EditScript, LoadsTheBundledScripts) {
    const EditScript s =
        loadEditScript(fs::path(IRT_TEST_DATA_DIR) / "edits" / "moved_caster.json");
    ASSERT_EQ(s.steps.size(), 6u);
    EXPECT_EQ(s.steps[0].kind, EditStep::Kind::Patch);
    EXPECT_EQ(s.steps[0].name, "caster into the key light's shaft");
    EXPECT_EQ(s.steps[0].where, "steps[0]");
    EXPECT_EQ(s.steps[0].line, 3);
    EXPECT_EQ(s.steps[1].kind, EditStep::Kind::Camera);
    EXPECT_FALSE(s.steps[1].up.has_value());
    EXPECT_EQ(s.steps[1].eye, Vec3(1.8, 2.2, 4.2));
    EXPECT_TRUE(s.steps[3].up.has_value());
}

TEST(EditScript, CameraStepKeepsFieldOfViewAndUp) {
    SceneDocument doc = SceneDocument::load(kStaleScene);
    const CameraDesc before = doc.description().camera;
    const EditScript s = parseEditScript(
        R"({"steps": [{"camera": {"eye": [1, 2, 3], "target": [0, 1, 0]}},
                      {"camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1]}}]})",
        "cam.json");
    EXPECT_EQ(stepPatch(s.steps[0]).size(), 2u);
    EXPECT_EQ(stepPatch(s.steps[1]).size(), 3u);
    const AppliedEdit e = applyEditStep(doc, s, 0);
    EXPECT_TRUE(e.cameraOnly);
    EXPECT_EQ(doc.description().camera.eye, Vec3(1, 2, 3));
    EXPECT_EQ(doc.description().camera.target, Vec3(0, 1, 0));
    EXPECT_EQ(doc.description().camera.up, before.up);
    EXPECT_EQ(doc.description().camera.fovYDeg, before.fovYDeg);
    applyEditStep(doc, s, 1);
    EXPECT_EQ(doc.description().camera.up, Vec3(0, 0, 1));
    EXPECT_EQ(doc.description().camera.fovYDeg, before.fovYDeg);
}

/// The SceneError that parsing `text` as "bad.json" throws.
SceneError parseError(const std::string& text) {
    try {
        parseEditScript(text, "bad.json");
    } catch (const SceneError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for: " << text;
    return SceneError("", "", 0, 0, "");
}

TEST(EditScript, ErrorsNameTheFileAndTheStep) {
    {
        const SceneError e =
            parseError("{\"steps\": [\n  {\"patch\": []},\n  {\"name\": \"x\"}\n]}");
        EXPECT_EQ(e.file(), "bad.json");
        EXPECT_EQ(e.jsonPath(), "steps[1]");
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(e.message().find("\"patch\""), std::string::npos) << e.what();
    }
    {
        const SceneError e =
            parseError("{\"steps\": [\n  {\"camera\": {\"eye\": [0, 1], \"target\": [0, 0, 0]}}]}");
        EXPECT_EQ(e.jsonPath(), "steps[0].camera.eye");
        EXPECT_EQ(e.line(), 2);
        EXPECT_NE(e.message().find("vec3"), std::string::npos) << e.what();
    }
    {
        const SceneError e =
            parseError(R"({"steps": [{"patch": [{"op": "jump", "path": "/x"}]}]})");
        EXPECT_EQ(e.jsonPath(), "steps[0].patch[0].op");
        EXPECT_NE(e.message().find("jump"), std::string::npos);
    }
    {
        const SceneError e = parseError(R"({"steps": [{"patch": [{"op": "add", "path": "/x"}]}]})");
        EXPECT_EQ(e.jsonPath(), "steps[0].patch[0]");
        EXPECT_NE(e.message().find("\"value\""), std::string::npos);
    }
    {
        const SceneError e = parseError(R"({"steps": [{"patch": [], "camera": {}}]})");
        EXPECT_NE(e.message().find("not both"), std::string::npos);
    }
    {
        const SceneError e = parseError(R"({"steps": [{"patch": [], "frob": 1}]})");
        EXPECT_EQ(e.jsonPath(), "steps[0].frob");
    }
    {
        const SceneError e = parseError("{\"steps\": [\n  {\"patch\": [}\n]}");
        EXPECT_EQ(e.line(), 2);
        EXPECT_GT(e.column(), 0);
        EXPECT_NE(e.message().find("invalid JSON"), std::string::npos);
    }
    {
        const SceneError e = parseError(R"({"steps": {}})");
        EXPECT_EQ(e.jsonPath(), "steps");
    }
    {
        const SceneError e = parseError(R"({"steps": null})");
        EXPECT_NE(e.message().find("got null"), std::string::npos) << e.what();
        EXPECT_EQ(e.message().find("null null"), std::string::npos) << e.what();
    }
    {
        // Placed as the scene loader places it, not nlohmann's bare exception text.
        const SceneError e = parseError("{\"steps\": [\n  {\"camera\": {\"fov\": 1e999}}]}");
        EXPECT_EQ(e.line(), 2);
        EXPECT_EQ(e.column(), 22);
        EXPECT_NE(e.message().find("expected a finite number, got 1e999"), std::string::npos)
            << e.what();
    }
    {
        const SceneError e = parseError(R"({"edits": []})");
        EXPECT_EQ(e.jsonPath(), "edits");
    }
    EXPECT_NO_THROW(parseEditScript(R"({"steps": []})", "empty.json"));
}

TEST(EditScript, MissingFile) {
    const fs::path missing = fs::path(IRT_TEST_DATA_DIR) / "edits" / "does-not-exist.json";
    try {
        loadEditScript(missing);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.file(), missing);
        EXPECT_NE(e.message().find("cannot open edit script"), std::string::npos);
    }
}

TEST(EditScript, StepThatDoesNotApplyNamesScriptStepAndScene) {
    SceneDocument doc = SceneDocument::load(kStaleScene);
    const std::string before = doc.text();
    const EditScript s = parseEditScript(
        "{\"steps\": [\n  {\"patch\": []},\n"
        "  {\"name\": \"bad colour\", \"patch\": [{\"op\": \"replace\", \"path\": "
        "\"/materials/red/diffuse\", \"value\": [1, 1]}]},\n"
        "  {\"camera\": {\"eye\": [0, 1, 0], \"target\": [0, 1, 0]}}\n]}",
        "script.json");
    EXPECT_TRUE(applyEditStep(doc, s, 0).empty());
    try {
        applyEditStep(doc, s, 1);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.file(), "script.json");
        EXPECT_EQ(e.jsonPath(), "steps[1].patch");
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(e.message().find("step 2 (\"bad colour\")"), std::string::npos) << e.what();
        EXPECT_NE(e.message().find("edit_stale.json"), std::string::npos) << e.what();
        EXPECT_NE(e.message().find("materials.red.diffuse"), std::string::npos) << e.what();
    }
    try {
        applyEditStep(doc, s, 2);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.jsonPath(), "steps[2].camera");
        EXPECT_NE(e.message().find("step 3"), std::string::npos) << e.what();
    }
    EXPECT_EQ(doc.text(), before);  // failed steps leave the document as it was
}

}  // namespace
}  // namespace irt
