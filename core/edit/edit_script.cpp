// SPDX-License-Identifier: MIT
//
// Edit scripts: the reader (a small checker over the JSON DOM that names every bad value
// by its JSON path, line and column, as the scene loader does) and the application of a
// step through SceneDocument.
#include "edit/edit_script.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "scene/json_locate.h"
#include "scene/json_parse.h"
#include "util/error.h"

namespace irt {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kMaxJsonDepth = 64;
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;

/// How a value reads in a message after "got ".
std::string describe(const Json& v) {
    std::string text = v.dump();
    if (text.size() > 40)
        text = text.substr(0, 37) + "...";
    if (v.is_null() || v.is_boolean())  // not "null null"
        return text;
    return std::string(v.type_name()) + " " + text;
}

/// The checks of one script's DOM; every failure is a SceneError at a JSON path.
class ScriptReader {
public:
    ScriptReader(std::string_view text, const fs::path& file) : text_(text), file_(file) {}

    EditScript read(const Json& root) const {
        if (!root.is_object())
            fail({},
                 "expected an edit script (a JSON object with \"steps\"), got " + describe(root));
        allowKeys(root, {}, {"steps"}, "an edit script");
        const JsonPath stepsPath = JsonPath().key("steps");
        if (!root.contains("steps"))
            fail({}, "missing key \"steps\" (the list of edits)");
        const Json& steps = root["steps"];
        if (!steps.is_array())
            fail(stepsPath, "expected the list of steps (a JSON array), got " + describe(steps));
        EditScript script;
        script.file = file_;
        for (std::size_t i = 0; i < steps.size(); ++i)
            script.steps.push_back(step(steps[i], stepsPath.index(i)));
        return script;
    }

private:
    [[noreturn]] void fail(const JsonPath& at, const std::string& message) const {
        const LineColumn lc = locate(at);
        throw SceneError(file_, at.str(), lc.line, lc.column, message);
    }

    LineColumn locate(const JsonPath& at) const {
        if (auto loc = locateJsonPath(text_, at))
            return lineColumnAt(text_, loc->valueOffset);
        return {};
    }

    void allowKeys(const Json& obj, const JsonPath& at, std::initializer_list<const char*> keys,
                   const std::string& what) const {
        for (const auto& [key, value] : obj.items()) {
            bool known = false;
            for (const char* k : keys) known = known || key == k;
            if (!known) {
                std::string names;
                for (const char* k : keys) names += std::string(names.empty() ? "" : ", ") + k;
                fail(at.key(key),
                     "unknown key \"" + key + "\" in " + what + " (expected: " + names + ")");
            }
        }
    }

    Vec3 vec3(const Json& v, const JsonPath& at) const {
        if (!v.is_array() || v.size() != 3)
            fail(at, "expected a vec3 (an array of 3 numbers), got " + describe(v));
        Vec3 out;
        for (int k = 0; k < 3; ++k) {
            if (!v[k].is_number() || !std::isfinite(v[k].get<double>()))
                fail(at.index(std::size_t(k)), "expected a finite number, got " + describe(v[k]));
            out[k] = v[k].get<double>();
        }
        return out;
    }

    void operation(const Json& op, const JsonPath& at) const {
        if (!op.is_object())
            fail(at, "expected a JSON Patch operation (an object with \"op\" and \"path\"), got " +
                         describe(op));
        if (!op.contains("op") || !op["op"].is_string())
            fail(at,
                 "a JSON Patch operation needs \"op\" (add, remove, replace, move, copy "
                 "or test)");
        const std::string name = op["op"].get<std::string>();
        const bool needsValue = name == "add" || name == "replace" || name == "test";
        const bool needsFrom = name == "move" || name == "copy";
        if (!needsValue && !needsFrom && name != "remove")
            fail(at.key("op"), "unknown JSON Patch operation \"" + name +
                                   "\" (expected add, remove, replace, move, copy or test)");
        if (!op.contains("path") || !op["path"].is_string())
            fail(at, "the \"" + name + "\" operation needs \"path\" (a JSON Pointer string)");
        if (needsValue && !op.contains("value"))
            fail(at, "the \"" + name + "\" operation needs \"value\"");
        if (needsFrom && (!op.contains("from") || !op["from"].is_string()))
            fail(at, "the \"" + name + "\" operation needs \"from\" (a JSON Pointer string)");
    }

    EditStep step(const Json& v, const JsonPath& at) const {
        if (!v.is_object())
            fail(at,
                 "expected a step (an object with \"patch\" or \"camera\"), got " + describe(v));
        allowKeys(v, at, {"name", "patch", "camera"}, "a step");
        EditStep s;
        s.where = at.str();
        const LineColumn lc = locate(at);
        s.line = lc.line;
        s.column = lc.column;
        if (v.contains("name")) {
            if (!v["name"].is_string())
                fail(at.key("name"),
                     "expected the step's name (a string), got " + describe(v["name"]));
            s.name = v["name"].get<std::string>();
        }
        const bool patch = v.contains("patch"), camera = v.contains("camera");
        if (patch == camera)
            fail(at, patch ? "a step is either \"patch\" or \"camera\", not both"
                           : "a step needs \"patch\" (a JSON Patch) or \"camera\"");
        if (patch) {
            s.kind = EditStep::Kind::Patch;
            const Json& ops = v["patch"];
            if (!ops.is_array())
                fail(at.key("patch"),
                     "expected a JSON Patch (an array of operations), got " + describe(ops));
            for (std::size_t i = 0; i < ops.size(); ++i)
                operation(ops[i], at.key("patch").index(i));
            s.patch = ops;
        } else {
            s.kind = EditStep::Kind::Camera;
            const Json& c = v["camera"];
            const JsonPath cat = at.key("camera");
            if (!c.is_object())
                fail(cat, "expected a camera (an object with \"eye\" and \"target\"), got " +
                              describe(c));
            allowKeys(c, cat, {"eye", "target", "up"}, "a camera step");
            if (!c.contains("eye") || !c.contains("target"))
                fail(cat, "a camera step needs \"eye\" and \"target\"");
            s.eye = vec3(c["eye"], cat.key("eye"));
            s.target = vec3(c["target"], cat.key("target"));
            if (c.contains("up"))
                s.up = vec3(c["up"], cat.key("up"));
        }
        return s;
    }

    std::string_view text_;
    fs::path file_;
};

Json vec3Json(const Vec3& v) {
    return Json::array({v.x, v.y, v.z});
}

}  // namespace

EditScript parseEditScript(std::string_view text, const fs::path& fileForErrors) {
    if (text.size() > kMaxFileBytes)
        throw SceneError(fileForErrors, "", 0, 0,
                         "edit script is " + std::to_string(text.size()) +
                             " bytes, more than the limit of " + std::to_string(kMaxFileBytes));
    const Json root = parseJsonText(text, fileForErrors, kMaxJsonDepth);
    if (auto dup = findDuplicateKey(text)) {
        const LineColumn lc = lineColumnAt(text, dup->keyOffset);
        throw SceneError(fileForErrors, dup->path.str(), lc.line, lc.column,
                         "duplicate key (each key may appear once in an object)");
    }
    return ScriptReader(text, fileForErrors).read(root);
}

EditScript loadEditScript(const fs::path& file) {
    std::error_code ec;
    const fs::file_status st = fs::status(file, ec);
    if (ec || !fs::exists(st))
        throw SceneError(
            file, "", 0, 0,
            "cannot open edit script: " + (ec ? ec.message() : std::string("no such file")));
    if (!fs::is_regular_file(st))
        throw SceneError(file, "", 0, 0, "cannot open edit script: not a regular file");
    const std::uintmax_t size = fs::file_size(file, ec);
    if (!ec && size > kMaxFileBytes)
        throw SceneError(file, "", 0, 0,
                         "edit script is " + std::to_string(size) +
                             " bytes, more than the limit of " + std::to_string(kMaxFileBytes));
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f)
        throw SceneError(file, "", 0, 0,
                         std::string("cannot open edit script: ") + std::strerror(errno));
    std::string text;
    char buffer[1 << 16];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed)
        throw SceneError(file, "", 0, 0, "cannot read edit script");
    return parseEditScript(text, file);
}

Json stepPatch(const EditStep& step) {
    if (step.kind == EditStep::Kind::Patch)
        return step.patch;
    // "add" on an object member replaces it, and also works where the member is absent.
    Json patch = Json::array();
    patch.push_back({{"op", "add"}, {"path", "/camera/eye"}, {"value", vec3Json(step.eye)}});
    patch.push_back({{"op", "add"}, {"path", "/camera/target"}, {"value", vec3Json(step.target)}});
    if (step.up)
        patch.push_back({{"op", "add"}, {"path", "/camera/up"}, {"value", vec3Json(*step.up)}});
    return patch;
}

AppliedEdit applyEditStep(SceneDocument& doc, const EditScript& script, std::size_t index) {
    const EditStep& step = script.steps.at(index);
    try {
        return doc.apply(stepPatch(step));
    } catch (const SceneError& e) {
        const char* part = step.kind == EditStep::Kind::Patch ? ".patch" : ".camera";
        throw SceneError(script.file, step.where + part, step.line, step.column,
                         stepLabel(script, index) + " does not apply to the scene: " + e.what());
    }
}

std::string stepLabel(const EditScript& script, std::size_t index) {
    std::string label = "step " + std::to_string(index + 1);
    const std::string& name = script.steps.at(index).name;
    if (!name.empty())
        label += " (\"" + name + "\")";
    return label;
}

}  // namespace irt
