// SPDX-License-Identifier: MIT
#include "studio/document.h"

#include "scene/save.h"
#include "studio/patch_command.h"
#include "util/error.h"

namespace irt::studio {

StudioDocument::StudioDocument(QObject* parent) : QObject(parent) {
    connect(&undo_, &QUndoStack::cleanChanged, this,
            [this](bool) { Q_EMIT modifiedChanged(isModified()); });
}

bool StudioDocument::applyEdit(const Json& patch, const QString& label, const QString& mergeKey) {
    AppliedEdit edit;
    try {
        edit = doc_.apply(patch);
    } catch (const Error& e) {
        Q_EMIT errorOccurred(label + ": " + QString::fromStdString(e.what()));
        return false;
    }
    if (edit.empty())
        return true;
    bool cameraOnly = edit.cameraOnly;
    undo_.push(new PatchCommand(this, std::move(edit), label, mergeKey));
    Q_EMIT changed(cameraOnly);
    return true;
}

void StudioDocument::applyRecorded(const Json& patch, bool undoing) {
    try {
        AppliedEdit edit = doc_.apply(patch);
        Q_EMIT changed(edit.cameraOnly);
    } catch (const Error& e) {
        // The stack has already moved; its commands no longer fit the scene. They are
        // dropped once the stack is done with this one (not from inside its undo()).
        diverged_ = true;
        QMetaObject::invokeMethod(
            this, [this] { undo_.clear(); }, Qt::QueuedConnection);
        Q_EMIT errorOccurred(
            (undoing ? tr("Undo failed: %1. The scene is as it was before the undo; the undo "
                          "history is cleared, and the scene keeps its unsaved changes.")
                     : tr("Redo failed: %1. The scene is as it was before the redo; the undo "
                          "history is cleared, and the scene keeps its unsaved changes."))
                .arg(QString::fromStdString(e.what())));
        Q_EMIT modifiedChanged(true);
    }
}

void StudioDocument::replace(SceneDocument doc, const QString& path, bool recovered) {
    doc_ = std::move(doc);
    undo_.clear();
    undo_.setClean();
    recovered_ = recovered;
    diverged_ = false;
    bool pathChanged = path != filePath_;
    filePath_ = path;
    Q_EMIT reset();
    if (pathChanged)
        Q_EMIT filePathChanged(filePath_);
    Q_EMIT modifiedChanged(isModified());
}

void StudioDocument::newScene() {
    replace(SceneDocument(), QString(), false);
}

bool StudioDocument::open(const QString& path, QString* error) {
    try {
        SceneDocument doc = SceneDocument::load(path.toStdString());
        replace(std::move(doc), path, false);
        Q_EMIT message(tr("Opened %1").arg(path));
        return true;
    } catch (const Error& e) {
        if (error)
            *error = QString::fromStdString(e.what());
        return false;
    }
}

bool StudioDocument::save(QString* error) {
    if (filePath_.isEmpty()) {
        if (error)
            *error = tr("The scene has no file yet; use Save As.");
        return false;
    }
    return saveAs(filePath_, error);
}

bool StudioDocument::saveAs(const QString& path, QString* error) {
    std::filesystem::path old = doc_.sourceFile();
    const auto before = doc_.snapshot();
    try {
        if (std::filesystem::path(path.toStdString()) != old)
            doc_.setSourceFile(path.toStdString());
        saveScene(doc_.description(), path.toStdString());
    } catch (const Error& e) {
        if (doc_.sourceFile() != old)
            doc_.setSourceFile(old);
        if (error)
            *error = QString::fromStdString(e.what());
        return false;
    }
    recovered_ = false;
    diverged_ = false;
    undo_.setClean();
    if (path != filePath_) {
        filePath_ = path;
        Q_EMIT filePathChanged(filePath_);
    }
    Q_EMIT modifiedChanged(false);
    // Saved elsewhere, the scene's texture files resolve against the new folder: a new
    // description, which the viewport must render (it held the old folder's files).
    if (doc_.description().textures != before->textures)
        Q_EMIT changed(false);
    Q_EMIT message(tr("Saved %1").arg(path));
    return true;
}

void StudioDocument::restore(SceneDocument doc, const QString& path) {
    replace(std::move(doc), path, true);
}

}  // namespace irt::studio
