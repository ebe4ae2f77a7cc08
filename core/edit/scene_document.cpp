// SPDX-License-Identifier: MIT
#include "edit/scene_document.h"

#include "scene/save.h"
#include "util/error.h"

namespace irt {
namespace {

/// nlohmann's message without its "[json.exception.out_of_range.403] " prefix, which means
/// nothing to the person whose edit it is.
std::string withoutExceptionId(const nlohmann::json::exception& e) {
    std::string what = e.what();
    if (what.rfind("[json.exception.", 0) == 0)
        if (const std::size_t end = what.find("] "); end != std::string::npos)
            what.erase(0, end + 2);
    return what;
}

std::string pointerOf(const Json& op) {
    if (op.is_object() && op.contains("path") && op["path"].is_string())
        return op["path"].get<std::string>();
    return {};
}

/// The JSON path of a JSON pointer in the loader's notation: /objects/3/name →
/// objects[3].name.
std::string jsonPathOf(const std::string& pointer) {
    std::string out;
    size_t pos = 0;
    while (pos < pointer.size() && pointer[pos] == '/') {
        size_t next = pointer.find('/', pos + 1);
        std::string token =
            pointer.substr(pos + 1, next == std::string::npos ? next : next - pos - 1);
        bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
        if (index)
            out += "[" + token + "]";
        else
            out += (out.empty() ? "" : ".") + token;
        if (next == std::string::npos)
            break;
        pos = next;
    }
    return out;
}

}  // namespace

SceneDocument::SceneDocument() {
    assign(SceneDescription{});
}

SceneDocument::SceneDocument(SceneDescription scene, LoadOptions options) : options_(options) {
    // Round-trip once so that what the document holds is exactly what a file would load.
    assign(parseScene(sceneToJson(scene), scene.sourceFile, options_));
}

SceneDocument SceneDocument::load(const std::filesystem::path& file, const LoadOptions& options) {
    SceneDocument doc;
    doc.options_ = options;
    doc.assign(loadScene(file, options));
    return doc;
}

SceneDocument SceneDocument::parse(const std::string& text, const std::filesystem::path& file,
                                   const LoadOptions& options) {
    SceneDocument doc;
    doc.options_ = options;
    doc.assign(parseScene(text, file, options));
    return doc;
}

void SceneDocument::assign(SceneDescription scene) {
    json_ = Json::parse(sceneToJson(scene));
    scene_ = std::make_shared<const SceneDescription>(std::move(scene));
}

std::string SceneDocument::text() const {
    return sceneToJson(*scene_);
}

namespace {

/// `doc` with `patch` applied, or SceneError naming the first operation's place.
Json patchedOrThrow(const Json& doc, const Json& patch, const std::filesystem::path& file) {
    try {
        return doc.patch(patch);
    } catch (const nlohmann::json::exception& e) {
        std::string where;
        for (const Json& op : patch)
            if (!pointerOf(op).empty()) {
                where = jsonPathOf(pointerOf(op));
                break;
            }
        throw SceneError(file, where, 0, 0, "the edit does not apply: " + withoutExceptionId(e));
    }
}

/// The loader has the last word on what a scene may hold; its errors name the JSON path.
/// Their line and column would be those of this dump, not of anything the user has.
SceneDescription validated(const Json& doc, const std::filesystem::path& file,
                           const LoadOptions& options) {
    try {
        return parseScene(doc.dump(2), file, options);
    } catch (const SceneError& e) {
        throw SceneError(e.file(), e.jsonPath(), 0, 0, e.message());
    }
}

Json canonicalJson(const SceneDescription& scene, const std::filesystem::path& file) {
    try {
        return Json::parse(sceneToJson(scene));
    } catch (const Error& e) {
        throw SceneError(file, "", 0, 0, e.what());
    }
}

}  // namespace

AppliedEdit SceneDocument::apply(const Json& patch) {
    const std::filesystem::path& file = scene_->sourceFile;
    if (!patch.is_array())
        throw SceneError(file, "", 0, 0, "an edit must be a JSON Patch (an array of operations)");
    if (patchTouchesOnlyCamera(patch))
        return applyToCamera(patch);
    const SceneDescription scene = validated(patchedOrThrow(json_, patch, file), file, options_);
    Json canonical = canonicalJson(scene, file);
    AppliedEdit edit;
    edit.forward = Json::diff(json_, canonical);
    edit.inverse = Json::diff(canonical, json_);
    edit.cameraOnly = !edit.forward.empty() && patchTouchesOnlyCamera(edit.forward);
    json_ = std::move(canonical);
    scene_ = std::make_shared<const SceneDescription>(std::move(scene));
    return edit;
}

AppliedEdit SceneDocument::applyToCamera(const Json& patch) {
    // A camera move (a navigation step, many a second) re-validates only the camera: the
    // loader reads it apart from every other section, and nothing else refers to it, so a
    // document of the camera alone fails exactly where the whole scene would, and its
    // canonical camera is the whole scene's. The rest of the scene is not parsed again.
    const std::filesystem::path& file = scene_->sourceFile;
    Json alone = {{"format", json_.at("format")}, {"version", json_.at("version")}};
    if (json_.contains("camera"))
        alone["camera"] = json_["camera"];
    const SceneDescription camera = validated(patchedOrThrow(alone, patch, file), file, options_);
    const Json canonical = canonicalJson(camera, file);
    const Json before = {{"camera", json_.at("camera")}};
    const Json after = {{"camera", canonical.at("camera")}};
    AppliedEdit edit;
    edit.forward = Json::diff(before, after);
    edit.inverse = Json::diff(after, before);
    edit.cameraOnly = !edit.forward.empty();
    if (edit.empty())
        return edit;
    json_["camera"] = after["camera"];
    auto scene = std::make_shared<SceneDescription>(*scene_);
    scene->camera = camera.camera;
    scene_ = std::move(scene);
    return edit;
}

void SceneDocument::setSourceFile(const std::filesystem::path& file) {
    SceneDescription scene = parseScene(text(), file, options_);
    scene_ = std::make_shared<const SceneDescription>(std::move(scene));
}

bool patchTouchesOnlyCamera(const Json& patch) {
    if (!patch.is_array() || patch.empty())
        return false;
    for (const Json& op : patch) {
        std::string p = pointerOf(op);
        if (p != "/camera" && p.rfind("/camera/", 0) != 0)
            return false;
        if (op.is_object() && op.contains("from")) {
            if (!op["from"].is_string())
                return false;  // malformed: the general path reports it
            std::string f = op["from"].get<std::string>();
            if (f != "/camera" && f.rfind("/camera/", 0) != 0)
                return false;
        }
    }
    return true;
}

}  // namespace irt
