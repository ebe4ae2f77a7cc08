// SPDX-License-Identifier: MIT
#include "studio/texture_watch.h"

#include <QFileInfo>
#include <set>

namespace irt::studio {

TextureFileWatch::TextureFileWatch(QObject* parent) : QObject(parent) {
    connect(&watch_, &PathWatch::look, this, &TextureFileWatch::check);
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
        if (f.textures.isEmpty())  // new: what it holds now is the baseline
            f.disk = WatchedFile::of(path);
        f.textures = std::move(textures);
    }
    if (!same)  // an edit that names no other file leaves the watches as they are
        watch_.setFiles(files());
}

QStringList TextureFileWatch::files() const {
    QStringList out;
    for (const auto& [path, f] : files_) out.push_back(path);
    return out;
}

void TextureFileWatch::check() {
    std::set<QString> rewritten, removed;
    bool unsettled = false, unreadable = false;
    for (auto& [path, f] : files_) {
        switch (f.disk.look(path)) {
            case WatchedFile::Seen::Nothing:
                break;
            case WatchedFile::Seen::Unreadable:
                unreadable = true;
                break;
            case WatchedFile::Seen::Unsettled:
                unsettled = true;
                break;
            case WatchedFile::Seen::Removed:
                removed.insert(f.textures.begin(), f.textures.end());
                break;
            case WatchedFile::Seen::Rewritten:
            case WatchedFile::Seen::Restored:  // the scene could not render without it
                rewritten.insert(f.textures.begin(), f.textures.end());
                break;
        }
    }
    if (unsettled)
        watch_.lookAgainSoon();
    if (unreadable)
        watch_.lookAgainLater();
    if (!rewritten.empty() || !removed.empty())
        Q_EMIT changed(QStringList(rewritten.begin(), rewritten.end()),
                       QStringList(removed.begin(), removed.end()));
}

}  // namespace irt::studio
