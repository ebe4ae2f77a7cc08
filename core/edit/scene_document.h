// SPDX-License-Identifier: MIT
//
// SceneDocument: the scene being edited, held twice: as canonical JSON (what the file
// says, in the form irt::sceneToJson writes) and as the validated SceneDescription that
// JSON parses into. Every edit is an RFC 6902 JSON Patch applied to the JSON; the result
// is re-validated with the loader and re-canonicalised before it replaces the document,
// so the document is always a scene the renderer can build. The inverse patch is computed
// when the edit is applied, which makes undo and redo (and replaying an edit log) exact.
// No Qt here: the studio wraps these patches in QUndoCommands.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/description.h"
#include "scene/load.h"

namespace irt {

using Json = nlohmann::json;

/// An applied edit: the patch that took the document from its old state to the new one
/// (both canonical), and the patch that takes it back.
struct AppliedEdit {
    Json forward = Json::array();
    Json inverse = Json::array();
    bool cameraOnly = false;  ///< every operation touched only `/camera`
    bool empty() const { return forward.empty(); }
};

class SceneDocument {
public:
    /// An empty scene (default camera and settings, nothing else), with no file.
    SceneDocument();
    /// Takes `scene` as it is; its sourceFile is where texture paths resolve. Throws
    /// SceneError if the scene does not survive a save and reload.
    explicit SceneDocument(SceneDescription scene, LoadOptions options = {});

    /// Reads and validates `file` (loadScene). Throws SceneError.
    static SceneDocument load(const std::filesystem::path& file, const LoadOptions& options = {});
    /// Validates scene text as if read from `file` (parseScene). Throws SceneError.
    static SceneDocument parse(const std::string& text, const std::filesystem::path& file,
                               const LoadOptions& options = {});

    const Json& json() const { return json_; }
    const SceneDescription& description() const { return *scene_; }
    /// The description as an immutable snapshot that a render thread may keep.
    std::shared_ptr<const SceneDescription> snapshot() const { return scene_; }
    /// The canonical file text (sceneToJson), byte-stable across save and load.
    std::string text() const;
    const std::filesystem::path& sourceFile() const { return scene_->sourceFile; }

    /// Applies an RFC 6902 patch. On success the document is the validated, canonical
    /// result and the returned edit holds the forward and inverse patches (empty when
    /// nothing changed). Throws SceneError (a patch that does not apply, or a result that
    /// does not validate) and then leaves the document as it was.
    AppliedEdit apply(const Json& patch);

    /// Moves the document to `file` (Save As): texture paths resolve against its folder
    /// from now on. Throws SceneError if the scene does not validate there (a texture
    /// that would leave the new folder's sandbox); the document is then unchanged.
    void setSourceFile(const std::filesystem::path& file);

private:
    void assign(SceneDescription scene);
    /// A part of the scene that the loader validates apart from the rest.
    struct Part {
        enum Kind { Camera, Material, Lights, Object } kind = Camera;
        std::string material;  ///< Kind::Material: its name
        /// Kind::Object: its child indices from the top-level list down
        std::vector<std::size_t> object;
        bool operator==(const Part&) const = default;
    };
    /// The part every operation of `patch` lies in: the camera, strictly below one existing
    /// material (its name stays), strictly below existing lights (their number stays), or
    /// strictly below one existing object (the deepest that holds every operation).
    std::optional<Part> partOf(const Json& patch) const;
    /// apply() for a patch confined to `part`: validates that part alone. Nullopt when
    /// only the whole scene can say (the result might pass the loader's size limit, an
    /// object's names change, or the patch does not apply).
    std::optional<AppliedEdit> applyToPart(const Json& patch, const Part& part);

    Json json_;
    /// json_.dump(2).size(), what the loader's size limit sees (unknown after a whole-scene
    /// edit until a part's edit needs it).
    std::optional<std::size_t> dumpBytes_;
    std::shared_ptr<const SceneDescription> scene_;
    LoadOptions options_;
};

/// Whether every operation of `patch` addresses `/camera` or something below it.
bool patchTouchesOnlyCamera(const Json& patch);

}  // namespace irt
