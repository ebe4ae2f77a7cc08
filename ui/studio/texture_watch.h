// SPDX-License-Identifier: MIT
//
// TextureFileWatch: the image files of the open scene's textures, watched for another
// program's saves (a paint program writing the texture a look-development artist is
// trying). The watch covers each file and its folder (a save by rename ends a watch on the
// file alone); a burst of changes is looked at once, 250 ms after the last, and a file
// counts as changed when its bytes differ from those last seen, or when it appears or goes.
// The main window then has the viewport build the scene again: the texels are compared at
// the build (diffScenes), so only what the texture reaches is rendered again.
#pragma once

#include <QFileSystemWatcher>
#include <QObject>
#include <QStringList>
#include <QTimer>
#include <map>

#include "scene/description.h"
#include "studio/disk_stamp.h"

namespace irt::studio {

class TextureFileWatch : public QObject {
    Q_OBJECT
public:
    explicit TextureFileWatch(QObject* parent = nullptr);

    /// Watches the files of `scene`'s image textures. A file watched already keeps what it
    /// was last seen to hold, so an edit of the scene does not read it again.
    void watch(const SceneDescription& scene);
    /// The files watched (absolute paths), for tests.
    QStringList files() const;

Q_SIGNALS:
    /// The files of these textures (by name, in name order) changed on disk.
    void changed(const QStringList& textures);

private:
    void check();

    struct File {
        QStringList textures;  ///< the textures that read it
        DiskStamp stamp;
    };
    QFileSystemWatcher watcher_;
    QTimer checkTimer_;
    std::map<QString, File> files_;  ///< by absolute path
};

}  // namespace irt::studio
