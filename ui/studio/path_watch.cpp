// SPDX-License-Identifier: MIT
#include "studio/path_watch.h"

#include <QFileInfo>
#include <set>

namespace irt::studio {

PathWatch::PathWatch(QObject* parent) : QObject(parent) {
    lookTimer_.setSingleShot(true);
    lookTimer_.setInterval(250);
    folderPoll_.setSingleShot(true);
    folderPoll_.setInterval(2000);
    auto lookNow = [this] {
        rearm();  // before the look, so that a change during it asks for another
        Q_EMIT look();
    };
    connect(&lookTimer_, &QTimer::timeout, this, lookNow);
    connect(&folderPoll_, &QTimer::timeout, this, lookNow);
    auto lookSoon = [this] { lookTimer_.start(); };
    connect(&watcher_, &QFileSystemWatcher::fileChanged, this, lookSoon);
    connect(&watcher_, &QFileSystemWatcher::directoryChanged, this, lookSoon);
}

void PathWatch::setFiles(const QStringList& files) {
    files_ = files;
    rearm();
}

void PathWatch::rearm() {
    const QStringList old = watcher_.files() + watcher_.directories();
    if (!old.isEmpty())
        watcher_.removePaths(old);
    std::set<QString> paths;
    bool folderMissing = false;
    for (const QString& path : files_) {
        const QFileInfo info(path);
        const QString folder = info.absolutePath();
        // The folder's own watch does not see the folder renamed away or replaced: its
        // parent's does.
        const QString parent = QFileInfo(folder).absolutePath();
        if (QFileInfo(parent).isDir())
            paths.insert(parent);
        if (QFileInfo(folder).isDir())
            paths.insert(folder);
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

WatchedFile WatchedFile::of(const QString& path) {
    WatchedFile f;
    const QFileInfo info(path);
    if (info.exists())
        f.stamp = DiskStamp::of(info, fileHash(path).value_or(QByteArray()));
    return f;
}

WatchedFile::Seen WatchedFile::look(const QString& path) {
    const QFileInfo info(path);
    DiskStamp now;  // exists = false
    if (info.exists()) {
        if (stamp.untouched(info)) {
            pending.reset();  // back as it was reported
            return Seen::Nothing;
        }
        const std::optional<QByteArray> hash = fileHash(path);
        if (!hash)
            return Seen::Nothing;  // unreadable: its next change (of rights too) looks again
        now = DiskStamp::of(info, *hash);
    }
    // Gone and still gone, or the bytes reported (a rewrite with the same bytes).
    if (now.exists == stamp.exists && (!now.exists || now.hash == stamp.hash)) {
        if (now.exists)
            stamp = now;  // the times moved, the bytes did not
        pending.reset();
        return Seen::Nothing;
    }
    const bool settled = pending && pending->exists == now.exists && pending->hash == now.hash &&
                         pending->size == now.size && pending->modified == now.modified;
    if (!settled) {
        pending = now;
        return Seen::Unsettled;
    }
    pending.reset();
    if (!now.exists) {
        stamp.exists = false;  // the hash stays: the same bytes back are Restored
        return Seen::Removed;
    }
    const bool restored = now.hash == stamp.hash;
    stamp = now;
    return restored ? Seen::Restored : Seen::Rewritten;
}

}  // namespace irt::studio
