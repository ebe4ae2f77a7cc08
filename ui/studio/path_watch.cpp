// SPDX-License-Identifier: MIT
#include "studio/path_watch.h"

#include <QFileInfo>
#include <algorithm>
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
    confirmTimer_.setSingleShot(true);
    confirmTimer_.setInterval(250);
    connect(&confirmTimer_, &QTimer::timeout, this, lookNow);
    retryPoll_.setSingleShot(true);
    retryPoll_.setInterval(2000);
    connect(&retryPoll_, &QTimer::timeout, this, lookNow);
    connect(&watcher_, &QFileSystemWatcher::fileChanged, this, &PathWatch::lookSoon);
    connect(&watcher_, &QFileSystemWatcher::directoryChanged, this, &PathWatch::lookSoon);
}

void PathWatch::lookSoon() {
    // A burst's look waits for 250 ms of quiet, but comes kMaxDelayMs after the burst's
    // first notice at the latest: the parent folder's notices (a sync tool's temporary
    // files) need never stop.
    if (!lookTimer_.isActive())
        burst_.start();
    lookTimer_.start(int(std::clamp<qint64>(kMaxDelayMs - burst_.elapsed(), 0, 250)));
}

void PathWatch::lookAgainSoon() {
    if (!confirmTimer_.isActive())
        confirmTimer_.start();  // notices do not put it off
}

void PathWatch::setFiles(const QStringList& files) {
    files_ = files;
    retryPoll_.stop();  // asked for the files before
    rearm();
}

void PathWatch::rearm() {
    const QStringList old = watcher_.files() + watcher_.directories();
    if (!old.isEmpty())
        watcher_.removePaths(old);
    std::set<QString> paths;
    bool folderMissing = false;
    auto watchFile = [&](const QString& path) {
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
    };
    for (const QString& path : files_) {
        watchFile(path);
        // Through symbolic links too, worked out afresh at each look: each link of a chain
        // and where it leads (even while that is gone), and the real folder of each, when a
        // folder on the way is a link.
        std::set<QString> seen{path};
        QString hop = path;
        for (int links = 0; links < kMaxLinks; ++links) {
            const QFileInfo info(hop);
            const QString folder = QFileInfo(info.absolutePath()).canonicalFilePath();
            if (!folder.isEmpty() && folder != info.absolutePath()) {
                const QString real = folder + QLatin1Char('/') + info.fileName();
                if (seen.insert(real).second)
                    watchFile(real);
            }
            if (!info.isSymLink())
                break;
            hop = info.symLinkTarget();  // absolute
            if (!seen.insert(hop).second)
                break;  // a cycle
            watchFile(hop);
        }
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
    if (info.isFile())
        f.stamp = DiskStamp::of(info, fileHash(path).value_or(QByteArray()));
    return f;
}

WatchedFile::Seen WatchedFile::look(const QString& path) {
    const QFileInfo info(path);
    DiskStamp now;  // exists = false: a folder or a FIFO in its place is no file either
    if (info.isFile()) {
        if (stamp.untouched(info)) {
            pending.reset();  // back as it was reported
            return Seen::Nothing;
        }
        const std::optional<QByteArray> hash = fileHash(path);
        if (!hash)
            return Seen::Unreadable;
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
