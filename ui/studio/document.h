// SPDX-License-Identifier: MIT
//
// StudioDocument: the open scene as the studio sees it. It owns the core SceneDocument
// (edit/scene_document.h), the QUndoStack whose commands wrap its JSON patches, and the
// file the scene came from. Every widget edits through applyEdit(); every change comes
// back as changed() (or reset() for a new or opened scene), so docks and the viewport
// never hold state of their own that could go stale.
#pragma once

#include <QObject>
#include <QString>
#include <QUndoStack>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "edit/object_follow.h"
#include "edit/scene_document.h"

namespace irt::studio {

class StudioDocument : public QObject {
    Q_OBJECT
public:
    explicit StudioDocument(QObject* parent = nullptr);

    const SceneDocument& scene() const { return doc_; }
    const SceneDescription& description() const { return doc_.description(); }
    std::shared_ptr<const SceneDescription> snapshot() const { return doc_.snapshot(); }
    const Json& json() const { return doc_.json(); }
    QUndoStack* undoStack() { return &undo_; }

    /// The scene file, or empty for an untitled scene.
    QString filePath() const { return filePath_; }
    /// The folder the scene's texture paths are relative to: its file's; for an untitled
    /// scene, the current folder, or the one it was in when its work was recovered.
    QString textureFolder() const;
    /// Unsaved changes (edits since the last save, a scene restored from recovery, or a
    /// scene whose undo history was dropped because an undo or redo failed, or one whose file
    /// another program changed).
    bool isModified() const { return recovered_ || diverged_ || stale_ || !undo_.isClean(); }
    /// The file no longer holds this scene (another program changed it, and the user kept
    /// this version): the scene is unsaved until it is saved again.
    void setFileChanged();

    /// Applies `patch` as one undoable step named `label`. Consecutive edits with the same
    /// non-empty `mergeKey` merge into one step (one slider drag). Returns false, and emits
    /// errorOccurred, when the edit is refused; the scene is then unchanged.
    bool applyEdit(const Json& patch, const QString& label, const QString& mergeKey = {});
    /// Builds the patch with `build` (an edit builder of edit/scene_edits.h) and applies it
    /// as above. A builder that refuses (throws Error: a name taken, a texture in use) is
    /// reported like a refused edit.
    bool applyEdit(const std::function<Json()>& build, const QString& label);

    /// An empty untitled scene.
    void newScene();
    /// Replaces the scene by `path`. On failure returns false with the loader's message
    /// (file:line:col: path: what) in `error`, and the open scene is untouched.
    bool open(const QString& path, QString* error);
    /// Saves atomically to filePath(); false with a message on failure.
    bool save(QString* error);
    /// Saves atomically to `path`, which becomes filePath(); false with a message on failure.
    bool saveAs(const QString& path, QString* error);
    /// Takes `doc` as the scene of `path` with unsaved changes (crash recovery).
    void restore(SceneDocument doc, const QString& path);

    /// Used by the undo commands: applies a recorded patch and announces it. A recorded
    /// patch can still be refused, when the files the scene names changed on disk since
    /// (a texture removed); then the scene stays as it is, which no longer matches the
    /// stack's position, so the history is dropped and the scene counts as modified.
    void applyRecorded(const Json& patch, bool undoing, std::optional<ObjectFollow> follow);

    /// While changed() is emitted for an edit, undo or redo that added, removed or moved
    /// objects: where each object of the tree went (edit/object_follow.h). Nullopt
    /// otherwise, and when it could not be told.
    const std::optional<ObjectFollow>& lastFollow() const { return lastFollow_; }

Q_SIGNALS:
    /// The scene changed by an edit, undo or redo, or its texture files resolve elsewhere
    /// (Save As to another folder); cameraOnly when only `/camera` did.
    void changed(bool cameraOnly);
    /// A different scene (new, open, restore) replaced the document.
    void reset();
    void filePathChanged(const QString& path);
    void modifiedChanged(bool modified);
    void errorOccurred(const QString& message);
    void message(const QString& text);

private:
    void replace(SceneDocument doc, const QString& path, bool recovered);
    /// Adds the image files the scene names now to historyTextures_.
    void noteTextures();
    /// Emits changed(cameraOnly) with lastFollow() set to `follow` meanwhile.
    void announce(bool cameraOnly, std::optional<ObjectFollow> follow);

    SceneDocument doc_;
    QUndoStack undo_;
    QString filePath_;
    bool recovered_ = false;
    bool diverged_ = false;  ///< an undo or redo failed: the scene is not the stack's
    bool stale_ = false;     ///< setFileChanged: the file holds something else now
    std::optional<ObjectFollow> lastFollow_;
    /// The image files (relative paths) that some state of the undo history names, so
    /// that Save As into another folder copies them too: an undo back to one of those
    /// states must find its files there. It only grows until the history is dropped: a redo
    /// branch that a new edit discarded keeps its images here (copied to no harm).
    std::set<std::string> historyTextures_;
    /// The gesture being merged: the scene's JSON before its first step (a copy made once a
    /// gesture), and the pointers its steps set.
    Json gestureStart_;
    std::set<std::string> gestureTouched_;
};

}  // namespace irt::studio
