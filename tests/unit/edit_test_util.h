// SPDX-License-Identifier: MIT
//
// What the editing tests share: a document edited by JSON patches with the renderer
// following through applyEdit, each frame checked against a fresh base render, and the
// patches of scenes/shadows.json they apply.
#pragma once

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "edit/scene_change.h"
#include "edit/scene_document.h"
#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "interp_test_util.h"

namespace irt::testing {

inline constexpr int kWidth = 96, kHeight = 72;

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
    /// Gives the renderer the fast path (SPEC 5).
    void setIdRasterizer(std::unique_ptr<IdRasterizer> r) {
        renderer_.setIdRasterizer(std::move(r));
    }
    /// Renders the document's camera.
    InterpFrame render() { return renderer_.render(camera(), {}); }
    /// Renders the document's camera and checks it against a fresh base render.
    InterpFrame renderAndVerify(const char* what) {
        InterpFrame f = render();
        const FrameResult base = renderBase(*scene_, camera(), {});
        const VerifyResult v = verifyFrame(f.frame.image, base.image, renderer_.options().epsilon);
        EXPECT_EQ(v.violations, 0u) << what << ": max ratio " << v.maxRatio;
        return f;
    }
    const SceneChange& lastChange() const { return lastChange_; }
    const Scene& scene() const { return *scene_; }
    const SceneDocument& doc() const { return doc_; }

private:
    Camera camera() const { return Camera(doc_.description().camera, width_, height_); }

    SceneDocument doc_;
    std::unique_ptr<Scene> scene_;
    InterpRenderer renderer_;
    int width_, height_;
    SceneChange lastChange_;
};

inline Json replace(const std::string& path, const Json& value) {
    return Json::array({{{"op", "replace"}, {"path", path}, {"value", value}}});
}

/// shadows.json: deletes the mirror (objects[1]).
inline Json removeMirror() {
    return Json::array({{{"op", "remove"}, {"path", "/objects/1"}}});
}

/// shadows.json: adds a red box in the bulb's light.
inline Json addNewcomer() {
    const Json box = {{"name", "newcomer"},
                      {"material", "red"},
                      {"type", "box"},
                      {"min", {0.8, 0.0, 0.8}},
                      {"max", {1.2, 0.6, 1.2}}};
    return Json::array({{{"op", "add"}, {"path", "/objects/-"}, {"value", box}}});
}

}  // namespace irt::testing
