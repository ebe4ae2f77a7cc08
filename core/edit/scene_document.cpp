// SPDX-License-Identifier: MIT
#include "edit/scene_document.h"

#include <limits>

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
        // "-" is the end of an array, where "add" appends.
        bool index = token == "-" ||
                     (!token.empty() && token.find_first_not_of("0123456789") == std::string::npos);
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
    dumpBytes_.reset();
    scene_ = std::make_shared<const SceneDescription>(std::move(scene));
}

std::string SceneDocument::text() const {
    return sceneToJson(*scene_);
}

namespace {

/// Why RFC 6902 refuses `op` on `doc` where nlohmann lets it pass, or empty: nlohmann adds
/// under a number or a string as if nothing were there (so a move into one lost what it
/// moved) and removes what is not there.
std::string refusedByTheRfc(const Json& doc, const Json& op) {
    if (!op.is_object() || !op.contains("op") || !op["op"].is_string() || !op.contains("path") ||
        !op["path"].is_string())
        return {};  // malformed: nlohmann says how
    const std::string kind = op["op"].get<std::string>();
    const Json::json_pointer path(op["path"].get<std::string>());
    if ((kind == "add" || kind == "move" || kind == "copy") && !path.empty()) {
        const Json::json_pointer parent = path.parent_pointer();
        if (doc.contains(parent)) {
            const Json& into = doc.at(parent);
            if (!into.is_object() && !into.is_array())
                return "what it adds to, at " + parent.to_string() + ", is a " + into.type_name() +
                       ", not an object or a list";
        }
    }
    if (kind == "remove" && !doc.contains(path))
        return "there is nothing at " + path.to_string() + " to remove";
    // RFC 6902 4.4: "from" must not be a proper prefix of "path" (nlohmann removes it first
    // and then says the path's first key is not found).
    if (kind == "move" && op.contains("from") && op["from"].is_string()) {
        const std::string from = op["from"].get<std::string>(), to = path.to_string();
        if (to.size() > from.size() && to.compare(0, from.size(), from) == 0 &&
            to[from.size()] == '/')
            return "it moves " + from + " into itself, to " + to;
    }
    return {};
}

/// `doc` with `patch` applied, one operation at a time, or SceneError naming the operation
/// that failed: its number and its place (nlohmann's message says what failed, not where).
Json patchedOrThrow(const Json& doc, const Json& patch, const std::filesystem::path& file) {
    Json out = doc;
    for (std::size_t k = 0; k < patch.size(); ++k) {
        const Json& op = patch[k];
        std::string message;
        try {
            message = refusedByTheRfc(out, op);
            if (message.empty())
                out.patch_inplace(Json::array({op}));
        } catch (const nlohmann::json::exception& e) {
            message = withoutExceptionId(e);
        }
        if (message.empty())
            continue;
        std::string what = "operation " + std::to_string(k + 1);
        if (op.is_object() && op.contains("op") && op["op"].is_string())
            what += " (\"" + op["op"].get<std::string>() + "\")";
        throw SceneError(file, jsonPathOf(pointerOf(op)), 0, 0,
                         "the edit does not apply: " + what + ": " + message);
    }
    return out;
}

/// `json` with every section that canonical JSON leaves out when it is empty, so that an
/// edit script may add to a section that an earlier step emptied ("/lights/-") or that the
/// file never had ("/settings/epsilon"), as it could to the file it was written for.
Json withEverySection(Json json) {
    for (const char* list : {"views", "lights", "annotations", "paths"})
        if (!json.contains(list))
            json[list] = Json::array();
    for (const char* map : {"settings", "textures", "materials"})
        if (!json.contains(map))
            json[map] = Json::object();
    return json;
}

/// `json` less the sections withEverySection may have added that are still empty: what the
/// loader is given is then as long as the canonical text, which its size limit is on.
Json withoutEmptySections(Json json) {
    for (const char* section :
         {"views", "lights", "annotations", "paths", "settings", "textures", "materials"})
        if (const auto s = json.find(section); s != json.end() && s->empty())
            json.erase(s);
    return json;
}

/// The loader has the last word on what a scene may hold; its errors name the JSON path.
/// Their line and column would be those of this dump, not of anything the user has.
SceneDescription validated(const std::string& text, const std::filesystem::path& file,
                           const LoadOptions& options) {
    try {
        return parseScene(text, file, options);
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

namespace {

/// The reference tokens of a JSON pointer, unescaped ("/materials/a~1b" → materials, a/b);
/// nullopt for a string that is not a pointer.
std::optional<std::vector<std::string>> tokensOf(const std::string& pointer) {
    if (pointer.empty() || pointer[0] != '/')
        return std::nullopt;
    std::vector<std::string> tokens;
    std::string token;
    for (size_t i = 1; i <= pointer.size(); ++i) {
        if (i == pointer.size() || pointer[i] == '/') {
            tokens.push_back(std::move(token));
            token.clear();
        } else if (pointer[i] == '~') {
            if (i + 1 >= pointer.size() || (pointer[i + 1] != '0' && pointer[i + 1] != '1'))
                return std::nullopt;
            token += pointer[++i] == '0' ? '~' : '/';
        } else {
            token += pointer[i];
        }
    }
    return tokens;
}

/// Every pointer an operation addresses: its path, and for move and copy its from.
std::optional<std::vector<std::string>> pointersOf(const Json& op) {
    if (!op.is_object() || !op.contains("path") || !op["path"].is_string())
        return std::nullopt;
    std::vector<std::string> out{op["path"].get<std::string>()};
    if (op.contains("from")) {
        if (!op["from"].is_string())
            return std::nullopt;
        out.push_back(op["from"].get<std::string>());
    }
    return out;
}

}  // namespace

namespace {

/// An array index as a JSON pointer spells it (no sign, no leading zero) and short enough
/// to convert; nullopt otherwise.
std::optional<std::size_t> indexToken(const std::string& token) {
    if (token.empty() || token.size() > 6 ||
        token.find_first_not_of("0123456789") != std::string::npos ||
        (token.size() > 1 && token[0] == '0'))
        return std::nullopt;
    return std::stoul(token);
}

}  // namespace

std::optional<SceneDocument::Part> SceneDocument::partOf(const Json& patch) const {
    if (!patch.is_array() || patch.empty())
        return std::nullopt;
    std::optional<Part> part;
    for (const Json& op : patch) {
        const auto pointers = pointersOf(op);
        if (!pointers)
            return std::nullopt;
        for (const std::string& pointer : *pointers) {
            const auto t = tokensOf(pointer);
            if (!t || t->empty())
                return std::nullopt;
            constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
            const std::size_t index = t->size() >= 3 ? indexToken((*t)[1]).value_or(kNone) : kNone;
            Part here;
            if ((*t)[0] == "camera") {
                here.kind = Part::Camera;
            } else if ((*t)[0] == "materials" && t->size() >= 3 &&
                       scene_->materials.count((*t)[1])) {
                // Strictly below an existing material: its name stays, and so do the
                // objects' references to it.
                here.kind = Part::Material;
                here.material = (*t)[1];
            } else if ((*t)[0] == "lights" && index < scene_->lights.size()) {
                here.kind = Part::Lights;  // strictly below an existing light
            } else if ((*t)[0] == "objects" && index < scene_->objects.size()) {
                // Strictly below an existing object: the deepest one whose children the
                // pointer goes on through.
                here.kind = Part::Object;
                here.object = {index};
                const ObjectDesc* o = &scene_->objects[index];
                for (size_t k = 2; k + 2 < t->size() && (*t)[k] == "children"; k += 2) {
                    const std::optional<std::size_t> child = indexToken((*t)[k + 1]);
                    if (!child || *child >= o->children.size())
                        break;
                    here.object.push_back(*child);
                    o = &o->children[*child];
                }
            } else {
                return std::nullopt;
            }
            if (part && part->kind == Part::Object && here.kind == Part::Object) {
                // Operations below two objects lie below the deepest object that holds both.
                size_t common = 0;
                while (common < part->object.size() && common < here.object.size() &&
                       part->object[common] == here.object[common])
                    ++common;
                if (common == 0)
                    return std::nullopt;
                here.object.resize(common);
            } else if (part && !(*part == here)) {
                return std::nullopt;
            }
            part = here;
        }
    }
    return part;
}

AppliedEdit SceneDocument::apply(const Json& patch) {
    const std::filesystem::path& file = scene_->sourceFile;
    if (!patch.is_array())
        throw SceneError(file, "", 0, 0, "an edit must be a JSON Patch (an array of operations)");
    if (const std::optional<Part> part = partOf(patch))
        if (std::optional<AppliedEdit> edit = applyToPart(patch, *part))
            return *edit;
    const Json patched = patchedOrThrow(withEverySection(json_), patch, file);
    const SceneDescription scene = validated(withoutEmptySections(patched).dump(2), file, options_);
    Json canonical = canonicalJson(scene, file);
    AppliedEdit edit;
    edit.forward = Json::diff(json_, canonical);
    edit.inverse = Json::diff(canonical, json_);
    edit.cameraOnly = !edit.forward.empty() && patchTouchesOnlyCamera(edit.forward);
    // Nothing the diff sees changed (JSON compares -0.0 equal to 0.0): the document stays
    // as it was, as a part's edit leaves it, so no change goes without its undo.
    if (edit.empty())
        return edit;
    json_ = std::move(canonical);
    dumpBytes_.reset();
    scene_ = std::make_shared<const SceneDescription>(std::move(scene));
    return edit;
}

namespace {

/// `patch` with `prefix`, the pointer to one element, cut from the front of each of its
/// pointers (every one lies strictly below it), so that it applies to that element alone.
Json rebased(const Json& patch, const std::string& prefix) {
    Json out = patch;
    for (Json& op : out)
        for (const char* key : {"path", "from"})
            if (op.contains(key))
                op[key] = op[key].get<std::string>().substr(prefix.size());
    return out;
}

/// The names an object and the objects below it give, in order: every "name" the loader
/// might read in that subtree, and some it would refuse to reach.
void collectNames(const Json& object, std::vector<Json>* names) {
    if (!object.is_object())
        return;
    if (const auto n = object.find("name"); n != object.end())
        names->push_back(*n);
    if (const auto c = object.find("children"); c != object.end() && c->is_array())
        for (const Json& child : *c) collectNames(child, names);
}

std::vector<Json> namesOf(const Json& object) {
    std::vector<Json> names;
    collectNames(object, &names);
    return names;
}

/// Where an object lies in the scene and what the loader reads it under: how deep it is,
/// the material it inherits, and whether it is a CSG operand (SceneReader::object reads
/// nothing else of its ancestors).
struct ObjectPlace {
    std::string pointer;   ///< /objects/3/children/2
    std::string jsonPath;  ///< objects[3].children[2], as the loader's errors name it
    std::size_t depth = 1;
    std::string inherited;  ///< the nearest enclosing material; empty if none
    bool csgOperand = false;
};

ObjectPlace placeOf(const SceneDescription& scene, const std::vector<std::size_t>& path) {
    ObjectPlace place;
    place.pointer = "/objects";
    place.jsonPath = "objects";
    place.depth = path.size();
    const ObjectDesc* parent = nullptr;
    for (std::size_t k = 0; k < path.size(); ++k) {
        const ObjectDesc* o = parent ? &parent->children[path[k]] : &scene.objects[path[k]];
        if (parent) {
            place.pointer += "/children";
            place.jsonPath += ".children";
            if (!parent->material.empty())
                place.inherited = parent->material;
        }
        place.pointer += '/';  // appended apart: GCC 12 warns falsely on "/" + to_string()
        place.pointer += std::to_string(path[k]);
        place.jsonPath += '[';
        place.jsonPath += std::to_string(path[k]);
        place.jsonPath += ']';
        place.csgOperand = parent && std::holds_alternative<CsgDesc>(parent->shape);
        parent = o;
    }
    return place;
}

/// The `objects` list of the object's own document: the object under stand-ins for the
/// ancestors, such that the loader reads it as it does in the scene. They are as many (so
/// it is as deep), the outermost carries the material it inherits, and the innermost is a
/// union of it and a unit sphere when it is a CSG operand (`material`, any of the scene's,
/// is the sphere's when nothing is inherited). The object is the first child at each
/// level, so the loader meets it, and its errors, before anything else.
Json standInsAround(const Json& object, const ObjectPlace& place, const std::string& material) {
    Json node = object;
    for (std::size_t level = place.depth - 1; level >= 1; --level) {
        Json parent = {{"type", "group"}, {"children", Json::array({std::move(node)})}};
        if (level == place.depth - 1 && place.csgOperand) {
            parent["type"] = "union";
            Json operand = {
                {"type", "sphere"}, {"center", Json::array({0.0, 0.0, 0.0})}, {"radius", 1.0}};
            if (place.inherited.empty())
                operand["material"] = material;
            parent["children"].push_back(std::move(operand));
        }
        if (level == 1 && !place.inherited.empty())
            parent["material"] = place.inherited;
        node = std::move(parent);
    }
    return Json::array({std::move(node)});
}

/// The object within its own document's `objects` list (standInsAround).
const Json& objectIn(const Json& objects, std::size_t depth) {
    const Json* o = &objects.at(0);
    for (std::size_t level = 1; level < depth; ++level) o = &o->at("children").at(0);
    return *o;
}

const ObjectDesc& objectIn(const std::vector<ObjectDesc>& objects, std::size_t depth) {
    const ObjectDesc* o = &objects.at(0);
    for (std::size_t level = 1; level < depth; ++level) o = &o->children.at(0);
    return *o;
}

/// An error of the object's own document, where the whole scene has it.
SceneError placedAt(const SceneError& e, const ObjectPlace& place) {
    std::string alone = "objects[0]";
    for (std::size_t level = 1; level < place.depth; ++level) alone += ".children[0]";
    const std::string& path = e.jsonPath();
    if (path.rfind(alone, 0) != 0 ||
        (path.size() > alone.size() && path[alone.size()] != '.' && path[alone.size()] != '['))
        return e;
    return SceneError(e.file(), place.jsonPath + path.substr(alone.size()), e.line(), e.column(),
                      e.message());
}

}  // namespace

std::optional<AppliedEdit> SceneDocument::applyToPart(const Json& patch, const Part& part) {
    // The edits made many times a second (a navigation step, a slider drag, a number
    // field's arrows) re-validate only their part of the scene. The loader reads the
    // camera (given the paths, whose keyframes may take its up), a material (given the textures it
    // may name), the lights and an object (given the materials it may name, the names the other
    // objects hold, and what it reads of the ancestors: ObjectPlace) apart from every other
    // section, and a patch confined to one of them changes nothing that the rest refers to, so a
    // document of that part alone fails exactly where the whole scene would, and its canonical form
    // of the part is the whole scene's.
    const std::filesystem::path& file = scene_->sourceFile;
    const bool object = part.kind == Part::Object;
    const ObjectPlace place = object ? placeOf(*scene_, part.object) : ObjectPlace{};
    Json alone = {{"format", json_.at("format")}, {"version", json_.at("version")}};
    if ((part.kind == Part::Material || object) && json_.contains("textures"))
        alone["textures"] = json_["textures"];
    switch (part.kind) {
        case Part::Camera:
            alone["camera"] = json_.at("camera");
            // A keyframe without an up takes the camera's, which the loader checks against
            // the keyframe's view: the paths come along (the bound hunt found a camera step
            // that left such a keyframe along its up, and the next step blamed for it).
            if (json_.contains("paths"))
                alone["paths"] = json_["paths"];
            break;
        case Part::Material:
            alone["materials"] = {{part.material, json_.at("materials").at(part.material)}};
            break;
        case Part::Lights:
            alone["lights"] = json_.at("lights");
            break;
        case Part::Object:
            if (!json_.contains("materials") || json_["materials"].empty())
                return std::nullopt;  // a stand-in may need one
            alone["materials"] = json_["materials"];
            break;
    }
    // The object's own document in full, around `o` (the object as it was, or patched).
    const auto objectAlone = [&](const Json& o) {
        Json doc = alone;
        doc["objects"] = standInsAround(o, place, alone["materials"].begin().key());
        return doc;
    };
    if (object)
        alone = objectAlone(json_.at(Json::json_pointer(place.pointer)));
    // The part as the whole scene holds it: the section (or the one material) for the
    // others, the object itself for an object, whose patches lie at its pointer.
    const auto partIn = [&](const Json& doc) -> Json {
        switch (part.kind) {
            case Part::Camera:
                return {{"camera", doc.at("camera")}};
            case Part::Material:
                return {{"materials", {{part.material, doc.at("materials").at(part.material)}}}};
            case Part::Lights:
                return {{"lights", doc.at("lights")}};
            case Part::Object:
                break;
        }
        return objectIn(doc.at("objects"), place.depth);
    };
    Json patched;
    if (object) {
        // A patch that does not apply to the object, or that changes its names (unique
        // across the whole tree, and what annotations pin to), goes the whole scene's way:
        // its message then names the scene's own pointers.
        const Json& was = partIn(alone);
        try {
            Json edited = was;
            for (const Json& op : rebased(patch, place.pointer)) {
                if (!refusedByTheRfc(edited, op).empty())
                    return std::nullopt;
                edited.patch_inplace(Json::array({op}));
            }
            patched = objectAlone(edited);
        } catch (const nlohmann::json::exception&) {
            return std::nullopt;
        }
        if (namesOf(partIn(patched)) != namesOf(was))
            return std::nullopt;
    } else {
        patched = patchedOrThrow(alone, patch, file);
    }
    // The loader refuses a text over maxFileBytes. The part sits at the same depth in both
    // documents, so its dump changes by as much in each: a patch that would take the whole
    // scene's text over the limit goes the whole scene's way, to be refused as it was.
    const std::string text = patched.dump(2);
    if (!dumpBytes_)  // after a whole-scene edit; then kept up to date by the parts' edits
        dumpBytes_ = json_.dump(2).size();
    const std::size_t aloneBytes = alone.dump(2).size();
    const std::uintmax_t wholeBytes = *dumpBytes_ + text.size() - aloneBytes;
    if (wholeBytes > options_.maxFileBytes)
        return std::nullopt;
    const SceneDescription partial = [&] {
        try {
            return validated(text, file, options_);
        } catch (const SceneError& e) {
            if (object)
                throw placedAt(e, place);
            throw;
        }
    }();
    const Json canonical = canonicalJson(partial, file);
    const Json before = partIn(alone);
    const Json after = partIn(canonical);
    AppliedEdit edit;
    edit.forward = Json::diff(before, after, place.pointer);
    edit.inverse = Json::diff(after, before, place.pointer);
    edit.cameraOnly = part.kind == Part::Camera && !edit.forward.empty();
    if (edit.empty())
        return edit;
    auto scene = std::make_shared<SceneDescription>(*scene_);
    std::size_t afterBytes = 0;  // the after-state's part document, dumped as `alone` was
    switch (part.kind) {
        case Part::Camera:
            json_["camera"] = after["camera"];
            scene->camera = partial.camera;
            break;
        case Part::Material:
            json_["materials"][part.material] = after["materials"][part.material];
            scene->materials[part.material] = partial.materials.at(part.material);
            scene->textures = partial.textures;  // resolved again, as the whole scene's are
            break;
        case Part::Lights:
            json_["lights"] = after["lights"];
            scene->lights = partial.lights;
            break;
        case Part::Object: {
            json_[Json::json_pointer(place.pointer)] = after;
            ObjectDesc* o = &scene->objects[part.object[0]];
            for (std::size_t k = 1; k < part.object.size(); ++k) o = &o->children[part.object[k]];
            *o = objectIn(partial.objects, place.depth);
            scene->textures = partial.textures;
            afterBytes = objectAlone(after).dump(2).size();
            break;
        }
    }
    if (!object) {
        Json afterAlone = alone;
        for (auto& [key, value] : after.items()) afterAlone[key] = value;
        afterBytes = afterAlone.dump(2).size();
    }
    *dumpBytes_ = *dumpBytes_ + afterBytes - aloneBytes;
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
        const auto pointers = pointersOf(op);
        if (!pointers)
            return false;  // malformed: the general path reports it
        for (const std::string& pointer : *pointers) {
            const auto tokens = tokensOf(pointer);
            if (!tokens || tokens->empty() || (*tokens)[0] != "camera")
                return false;
        }
    }
    return true;
}

}  // namespace irt
