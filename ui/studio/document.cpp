// SPDX-License-Identifier: MIT
#include "studio/document.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <algorithm>
#include <filesystem>

#include "scene/save.h"
#include "studio/patch_command.h"
#include "studio/widgets.h"
#include "util/error.h"

namespace irt::studio {
namespace {

/// The value at `pointer` in `doc`; none where there is none (a key left at its default).
std::optional<Json> valueAt(const Json& doc, const std::string& pointer) {
    try {
        const Json::json_pointer at(pointer);
        if (doc.contains(at))
            return doc.at(at);
    } catch (const Json::exception&) {
        // "-" (the end of a list) or a malformed pointer: nothing there before the step
    }
    return std::nullopt;
}

}  // namespace

StudioDocument::StudioDocument(QObject* parent) : QObject(parent) {
    connect(&undo_, &QUndoStack::cleanChanged, this,
            [this](bool) { Q_EMIT modifiedChanged(isModified()); });
}

bool StudioDocument::applyEdit(const Json& patch, const QString& label, const QString& mergeKey) {
    // Where the objects go, told from the patch as asked (the recorded one is a diff).
    std::optional<ObjectFollow> follow;
    if (movesObjects(patch))
        follow = followObjects(shapeOf(doc_.description().objects), patch);
    // A run of a field's arrow or wheel steps is one undo step, as a slider drag is.
    const int step = activeStepGesture();
    const QString key = mergeKey.isEmpty() && step ? QString("step#%1").arg(step) : mergeKey;
    // The scene before a gesture's first step, and the places its steps set: when every one
    // holds what it held then (a key at its default is absent, so compare the places, not
    // the patches), the gesture changed nothing and its merged step goes.
    const auto* top = undo_.index() > 0 && undo_.index() == undo_.count()
                          ? dynamic_cast<const PatchCommand*>(undo_.command(undo_.index() - 1))
                          : nullptr;
    const bool continues = !key.isEmpty() && !follow && top && top->mergeKey() == key &&
                           undo_.index() != undo_.cleanIndex();
    if (!continues) {
        gestureStart_ = key.isEmpty() ? Json() : doc_.json();
        gestureTouched_.clear();
    }
    if (!key.isEmpty())
        for (const Json& op : patch)
            for (const char* field : {"path", "from"})
                if (op.is_object() && op.contains(field) && op[field].is_string())
                    gestureTouched_.insert(op[field].get<std::string>());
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
    bool backToStart = continues;
    for (auto it = gestureTouched_.begin(); backToStart && it != gestureTouched_.end(); ++it)
        backToStart = valueAt(doc_.json(), *it) == valueAt(gestureStart_, *it);
    undo_.push(new PatchCommand(this, std::move(edit), label, key, follow, backToStart));
    noteTextures();
    announce(cameraOnly, std::move(follow));
    return true;
}

bool StudioDocument::applyEdit(const std::function<Json()>& build, const QString& label) {
    Json patch;
    try {
        patch = build();
    } catch (const Error& e) {
        Q_EMIT errorOccurred(label + ": " + QString::fromStdString(e.what()));
        return false;
    }
    return applyEdit(patch, label);
}

void StudioDocument::announce(bool cameraOnly, std::optional<ObjectFollow> follow) {
    lastFollow_ = std::move(follow);
    Q_EMIT changed(cameraOnly);
    lastFollow_.reset();
}

void StudioDocument::applyRecorded(const Json& patch, bool undoing,
                                   std::optional<ObjectFollow> follow) {
    try {
        AppliedEdit edit = doc_.apply(patch);
        noteTextures();
        announce(edit.cameraOnly, std::move(follow));
    } catch (const Error& e) {
        // The stack has already moved; its commands no longer fit the scene. They are
        // dropped once the stack is done with this one (not from inside its undo()).
        diverged_ = true;
        QMetaObject::invokeMethod(
            this,
            [this] {
                undo_.clear();
                historyTextures_.clear();  // no state but this one to go back to
                noteTextures();
            },
            Qt::QueuedConnection);
        Q_EMIT errorOccurred(
            (undoing ? tr("Undo failed: %1. The scene is as it was before the undo; the undo "
                          "history is cleared, and the scene keeps its unsaved changes.")
                     : tr("Redo failed: %1. The scene is as it was before the redo; the undo "
                          "history is cleared, and the scene keeps its unsaved changes."))
                .arg(QString::fromStdString(e.what())));
        Q_EMIT modifiedChanged(true);
    }
}

void StudioDocument::noteTextures() {
    for (const auto& [name, t] : doc_.description().textures)
        if (t.kind == TextureDesc::Kind::File)
            historyTextures_.insert(t.file);
}

void StudioDocument::replace(SceneDocument doc, const QString& path, bool recovered) {
    doc_ = std::move(doc);
    undo_.clear();
    undo_.setClean();
    historyTextures_.clear();
    noteTextures();
    recovered_ = recovered;
    diverged_ = false;
    stale_ = false;
    bool pathChanged = path != filePath_;
    filePath_ = path;
    Q_EMIT reset();
    if (pathChanged)
        Q_EMIT filePathChanged(filePath_);
    Q_EMIT modifiedChanged(isModified());
}

void StudioDocument::setFileChanged() {
    if (stale_)
        return;
    stale_ = true;
    Q_EMIT modifiedChanged(true);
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

namespace {

bool sameBytes(const std::filesystem::path& a, const std::filesystem::path& b) {
    QFile fa(QString::fromStdString(a.string())), fb(QString::fromStdString(b.string()));
    return fa.open(QIODevice::ReadOnly) && fb.open(QIODevice::ReadOnly) && fa.size() == fb.size() &&
           fa.readAll() == fb.readAll();
}

/// What copyTexturesTo made: the files, and the folders it had to create for them.
struct CopiedTextures {
    std::vector<std::filesystem::path> files;
    std::vector<std::filesystem::path> folders;  ///< outermost first

    /// Removes what was made: a failed save leaves the target folder as it found it.
    void undo() {
        std::error_code ec;
        for (const auto& f : files) std::filesystem::remove(f, ec);
        for (auto it = folders.rbegin(); it != folders.rend(); ++it)
            std::filesystem::remove(*it, ec);  // only if empty: nothing of the user's goes
        files.clear();
        folders.clear();
    }

    /// Copies `from` to `to`, making its folders, and records what it made; false, with
    /// `ec` set where the system said why, when that fails.
    bool copy(const std::filesystem::path& from, const std::filesystem::path& to,
              std::error_code& ec) {
        namespace fs = std::filesystem;
        // The folders that are missing, outermost first, to be removed again on failure.
        std::vector<fs::path> missing;
        for (fs::path d = to.parent_path(); !d.empty() && !fs::exists(d, ec); d = d.parent_path()) {
            missing.insert(missing.begin(), d);
            if (d == d.parent_path())
                break;
        }
        fs::create_directories(to.parent_path(), ec);
        // Recorded even when that failed part way: undo removes only what is there, empty.
        folders.insert(folders.end(), missing.begin(), missing.end());
        if (ec || !fs::copy_file(from, to, ec) || ec)
            return false;
        files.push_back(to);
        return true;
    }
};

/// Saved into another folder, a scene's texture paths (relative to its folder, which they
/// may not leave) name files there: copies each image that is not there yet to the same
/// relative path. Throws Error, having left nothing behind, where a different file already
/// has that name (the scene would show it instead) or a copy fails.
CopiedTextures copyTexturesTo(const SceneDescription& scene, const std::filesystem::path& folder) {
    namespace fs = std::filesystem;
    std::vector<std::pair<fs::path, fs::path>> copies;
    for (const auto& [name, t] : scene.textures) {
        if (t.kind != TextureDesc::Kind::File || fs::path(t.file).is_absolute())
            continue;
        const fs::path to = folder / fs::path(t.file);
        std::error_code ec;
        if (fs::exists(to, ec)) {
            if (!fs::equivalent(to, t.resolvedPath, ec) && !sameBytes(to, t.resolvedPath))
                throw Error("texture '" + name + "': " + to.string() +
                            " already exists and is not the scene's " + t.resolvedPath.string() +
                            "; the saved scene would show it instead (save elsewhere, or "
                            "rename one of them)");
            continue;
        }
        if (std::none_of(copies.begin(), copies.end(),
                         [&](const auto& c) { return c.second == to; }))
            copies.emplace_back(t.resolvedPath, to);
    }
    CopiedTextures made;
    for (const auto& [from, to] : copies) {
        std::error_code ec;
        if (!made.copy(from, to, ec)) {
            const std::string why = ec ? ": " + ec.message() : std::string();
            made.undo();
            throw Error("cannot copy texture " + from.string() + " to " + to.string() + why);
        }
    }
    return made;
}

/// Copies, as copyTexturesTo does, the image files of `named` (relative paths) that the
/// undo history names but `scene` no longer does, from `from` to `folder`, into `made`.
/// These are for undo alone, so they do not stop the save: one that is gone, or whose name
/// the target folder already holds, stays out, and is returned.
std::vector<std::string> copyHistoryTextures(const std::set<std::string>& named,
                                             const SceneDescription& scene,
                                             const std::filesystem::path& from,
                                             const std::filesystem::path& folder,
                                             CopiedTextures& made) {
    namespace fs = std::filesystem;
    std::vector<std::string> left;
    for (const std::string& file : named) {
        if (fs::path(file).is_absolute() ||
            std::any_of(scene.textures.begin(), scene.textures.end(),
                        [&](const auto& t) { return t.second.file == file; }))
            continue;
        const fs::path source = from / fs::path(file), to = folder / fs::path(file);
        std::error_code ec;
        if (fs::exists(to, ec) && (fs::equivalent(to, source, ec) || sameBytes(to, source)))
            continue;
        if (!fs::is_regular_file(source, ec) || fs::exists(to, ec) || !made.copy(source, to, ec))
            left.push_back(file);
    }
    return left;
}

}  // namespace

bool StudioDocument::saveAs(const QString& path, QString* error) {
    namespace fs = std::filesystem;
    fs::path old = doc_.sourceFile();
    const auto before = doc_.snapshot();
    std::error_code ec;  // fs::absolute and current_path fail only without a current folder
    const fs::path target = fs::absolute(fs::path(path.toStdString()), ec).lexically_normal();
    // Into another folder, the textures go along (those not there already), and so do
    // those that an undo or redo may bring back.
    CopiedTextures copied;
    std::vector<std::string> leftOut;
    try {
        if (target != old) {
            const fs::path from = fs::path(textureFolder().toStdString());
            if (target.parent_path() != from.lexically_normal()) {
                copied = copyTexturesTo(doc_.description(), target.parent_path());
                leftOut = copyHistoryTextures(historyTextures_, doc_.description(), from,
                                              target.parent_path(), copied);
            }
            doc_.setSourceFile(target);
        }
        saveScene(doc_.description(), target);
    } catch (const Error& e) {
        copied.undo();
        if (doc_.sourceFile() != old)
            doc_.setSourceFile(old);
        if (error)
            *error = QString::fromStdString(e.what());
        return false;
    }
    for (const fs::path& p : copied.files)
        Q_EMIT message(
            tr("Copied texture %1 next to the scene").arg(QString::fromStdString(p.string())));
    for (const std::string& file : leftOut)
        Q_EMIT message(tr("Did not copy %1, which only the undo history names: it is gone, or "
                          "the new folder has another file of that name, so an undo back to it "
                          "fails or shows that file")
                           .arg(QString::fromStdString(file)));
    recovered_ = false;
    diverged_ = false;
    stale_ = false;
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

QString StudioDocument::textureFolder() const {
    const std::filesystem::path& file = doc_.sourceFile();
    return file.empty() ? QDir::currentPath()
                        : QFileInfo(QString::fromStdString(file.string())).absolutePath();
}

void StudioDocument::restore(SceneDocument doc, const QString& path) {
    replace(std::move(doc), path, true);
}

}  // namespace irt::studio
