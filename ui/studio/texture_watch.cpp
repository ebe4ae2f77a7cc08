// SPDX-License-Identifier: MIT
#include "studio/texture_watch.h"

#include <set>

namespace irt::studio {

TextureFileWatch::TextureFileWatch(QObject* parent) : QObject(parent) {
    checkTimer_.setSingleShot(true);
    checkTimer_.setInterval(250);
    connect(&checkTimer_, &QTimer::timeout, this, &TextureFileWatch::check);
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
    for (auto it = files_.begin(); it != files_.end();)
        it = wanted.count(it->first) ? std::next(it) : files_.erase(it);
    for (auto& [path, textures] : wanted) {
        File& f = files_[path];
        if (f.textures.isEmpty()) {  // new: what it holds now is the baseline
            const QFileInfo info(path);
            if (info.exists())
                f.stamp = DiskStamp::of(info, fileHash(path).value_or(QByteArray()));
        }
        f.textures = std::move(textures);
    }
    // The watcher's paths: exactly the files that exist, and their folders.
    std::set<QString> paths;
    for (const auto& [path, f] : files_) {
        const QFileInfo info(path);
        paths.insert(info.absolutePath());
        if (info.exists())
            paths.insert(path);
    }
    QStringList stale;
    for (const QString& p : watcher_.files() + watcher_.directories())
        if (!paths.count(p))
            stale.push_back(p);
    if (!stale.isEmpty())
        watcher_.removePaths(stale);
    const QStringList have = watcher_.files() + watcher_.directories();
    QStringList add;
    for (const QString& p : paths)
        if (!have.contains(p))
            add.push_back(p);
    if (!add.isEmpty())
        watcher_.addPaths(add);
}

QStringList TextureFileWatch::files() const {
    QStringList out;
    for (const auto& [path, f] : files_) out.push_back(path);
    return out;
}

void TextureFileWatch::check() {
    std::set<QString> changed;
    for (auto& [path, f] : files_) {
        const QFileInfo info(path);
        if (!info.exists()) {
            if (f.stamp.exists) {
                f.stamp.exists = false;  // the hash stays: the same bytes back are no change
                changed.insert(f.textures.begin(), f.textures.end());
            }
            continue;
        }
        // A file replaced by a rename is a new file, which the watch on the old one missed.
        if (!watcher_.files().contains(path))
            watcher_.addPath(path);
        if (f.stamp.untouched(info))
            continue;
        const std::optional<QByteArray> hash = fileHash(path);
        if (!hash)
            continue;  // being written, or unreadable: the next change looks again
        // A file that comes back counts even with the old bytes: the scene failed to build
        // without it.
        const bool differs = !f.stamp.exists || *hash != f.stamp.hash;
        f.stamp = DiskStamp::of(info, *hash);
        if (differs)
            changed.insert(f.textures.begin(), f.textures.end());
    }
    if (!changed.empty())
        Q_EMIT this->changed(QStringList(changed.begin(), changed.end()));
}

}  // namespace irt::studio
