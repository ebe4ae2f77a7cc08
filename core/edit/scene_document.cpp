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

AppliedEdit SceneDocument::apply(const Json& patch) {
    const std::filesystem::path& file = scene_->sourceFile;
    if (!patch.is_array())
        throw SceneError(file, "", 0, 0, "an edit must be a JSON Patch (an array of operations)");
    Json patched;
    try {
        patched = json_.patch(patch);
    } catch (const nlohmann::json::exception& e) {
        std::string where;
        for (const Json& op : patch)
            if (!pointerOf(op).empty()) {
                where = jsonPathOf(pointerOf(op));
                break;
            }
        throw SceneError(file, where, 0, 0, "the edit does not apply: " + withoutExceptionId(e));
    }
    // The loader has the last word on what a scene may hold; its errors name the JSON path.
    // Their line and column would be those of this dump, not of anything the user has.
    SceneDescription scene;
    try {
        scene = parseScene(patched.dump(2), file, options_);
    } catch (const SceneError& e) {
        throw SceneError(e.file(), e.jsonPath(), 0, 0, e.message());
    }
    Json canonical;
    try {
        canonical = Json::parse(sceneToJson(scene));
    } catch (const Error& e) {
        throw SceneError(file, "", 0, 0, e.what());
    }
    AppliedEdit edit;
    edit.forward = Json::diff(json_, canonical);
    edit.inverse = Json::diff(canonical, json_);
    edit.cameraOnly = !edit.forward.empty() && patchTouchesOnlyCamera(edit.forward);
    json_ = std::move(canonical);
    scene_ = std::make_shared<const SceneDescription>(std::move(scene));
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
        if (op.contains("from")) {
            std::string f = op["from"].get<std::string>();
            if (f != "/camera" && f.rfind("/camera/", 0) != 0)
                return false;
        }
    }
    return true;
}

}  // namespace irt
