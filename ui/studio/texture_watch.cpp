// SPDX-License-Identifier: MIT
#include "studio/texture_watch.h"

#include <QDir>
#include <set>

namespace irt::studio {

TextureFileWatch::TextureFileWatch(QObject* parent) : QObject(parent) {
    checkTimer_.setSingleShot(true);
    checkTimer_.setInterval(250);
    connect(&checkTimer_, &QTimer::timeout, this, &TextureFileWatch::check);
    folderPoll_.setSingleShot(true);
    folderPoll_.setInterval(2000);
    connect(&folderPoll_, &QTimer::timeout, this, &TextureFileWatch::check);
    auto checkSoon = [this] { checkTimer_.start(); };
    connect(&watcher_, &QFileSystemWatcher::fileChanged, this, checkSoon);
    connect(&watcher_, &QFileSystemWatcher::directoryChanged, this, checkSoon);
}

void TextureFileWatch::watch(const SceneDescription& scene) {
    std::map<QString, QStringList> wanted;
    for (const auto& [name, t] : scene.textures)
        if (t.kind == TextureDesc::Kind::File && !t.resolvedPath.empty())
            wanted[QFileInfo(QString::fromStdString(t.resolvedPath.string())).absoluteFilePath()]
                .push_back(QString::fromStdString(name));
    bool same = wanted.size() == files_.size();
    for (auto it = files_.begin(); it != files_.end();) {
        if (wanted.count(it->first)) {
            ++it;
        } else {
            it = files_.erase(it);
            same = false;
        }
    }
    for (auto& [path, textures] : wanted) {
        File& f = files_[path];
        if (f.textures.isEmpty()) {  // new: what it holds now is the baseline
            const QFileInfo info(path);
            if (info.exists())
                f.stamp = DiskStamp::of(info, fileHash(path).value_or(QByteArray()));
        }
        f.textures = std::move(textures);
    }
    if (!same)  // an edit that names no other file leaves the watches as they are
        rearm();
}

QStringList TextureFileWatch::files() const {
    QStringList out;
    for (const auto& [path, f] : files_) out.push_back(path);
    return out;
}

void TextureFileWatch::rearm() {
    const QStringList old = watcher_.files() + watcher_.directories();
    if (!old.isEmpty())
        watcher_.removePaths(old);
    std::set<QString> paths;
    bool folderMissing = false;
    for (const auto& [path, f] : files_) {
        const QFileInfo info(path);
        // The folder's own watch does not see the folder renamed away or replaced: its
        // parent's does.
        const QString parent = QFileInfo(info.absolutePath()).absolutePath();
        if (QFileInfo(parent).isDir())
            paths.insert(parent);
        if (QFileInfo(info.absolutePath()).isDir())
            paths.insert(info.absolutePath());
        else
            folderMissing = true;
        if (info.exists())
            paths.insert(path);
    }
    if (!paths.empty())
        watcher_.addPaths(QStringList(paths.begin(), paths.end()));
    if (folderMissing)
        folderPoll_.start();
    else
        folderPoll_.stop();
}

void TextureFileWatch::check() {
    std::set<QString> rewritten, removed;
    bool unsettled = false;
    for (auto& [path, f] : files_) {
        const QFileInfo info(path);
        DiskStamp now;  // exists = false
        if (info.exists()) {
            if (f.stamp.untouched(info)) {
                f.pending.reset();  // back as it was reported
                continue;
            }
            const std::optional<QByteArray> hash = fileHash(path);
            if (!hash) {
                unsettled = true;  // being written, or unreadable: look again
                continue;
            }
            now = DiskStamp::of(info, *hash);
        }
        // Gone and still gone, or the same bytes as reported (a rewrite with the same
        // bytes; the hash stays while a file is gone, so the same bytes back are none).
        const bool differs =
            now.exists != f.stamp.exists || (now.exists && now.hash != f.stamp.hash);
        if (!differs) {
            if (now.exists)
                f.stamp = now;  // the times moved, the bytes did not
            f.pending.reset();
            continue;
        }
        // Reported once a second look sees what this one saw.
        const bool settled = f.pending && f.pending->exists == now.exists &&
                             f.pending->hash == now.hash && f.pending->size == now.size &&
                             f.pending->modified == now.modified;
        if (!settled) {
            f.pending = now;
            unsettled = true;
            continue;
        }
        f.pending.reset();
        if (now.exists) {
            f.stamp = now;
            rewritten.insert(f.textures.begin(), f.textures.end());
        } else {
            f.stamp.exists = false;
            removed.insert(f.textures.begin(), f.textures.end());
        }
    }
    rearm();  // a file or folder replaced by a rename needs a watch of its own
    if (unsettled)
        checkTimer_.start();
    if (!rewritten.empty() || !removed.empty())
        Q_EMIT changed(QStringList(rewritten.begin(), rewritten.end()),
                       QStringList(removed.begin(), removed.end()));
}

}  // namespace irt::studio
