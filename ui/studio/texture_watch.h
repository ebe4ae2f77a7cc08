// SPDX-License-Identifier: MIT
//
// TextureFileWatch: the image files of the open scene's textures, watched for another
// program's saves (a paint program writing the texture a look-development artist is
// trying). The watch covers each file, its folder (a save by rename ends a watch on the
// file alone) and the folder's parent (which sees the folder renamed away or replaced),
// and is set up afresh after each look, since a file or folder replaced by a
// rename keeps its path in the watcher but not its watch; while a folder is missing, a look
// every 2 s finds it back. A burst of changes is looked at 250 ms after the last, and a file
// counts as changed once two looks in a row agree that its bytes differ from those last
// reported, or that it appeared or went (a file half written when first looked at is not
// reported until its writer is done).
// The main window then has the viewport build the scene again: the texels are compared at
// the build (diffScenes), so only what the texture reaches is rendered again.
#pragma once

#include <QFileSystemWatcher>
#include <QObject>
#include <QStringList>
#include <QTimer>
#include <map>
#include <optional>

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
    /// The files of these textures (by name, in name order) hold other bytes on disk
    /// (`rewritten`, a file that came back included) or are gone (`removed`).
    void changed(const QStringList& rewritten, const QStringList& removed);

private:
    void check();
    /// Watches exactly the files that exist and their folders, each watch made afresh;
    /// starts the poll while a folder is missing.
    void rearm();

    struct File {
        QStringList textures;  ///< the textures that read it
        DiskStamp stamp;       ///< what it held when last reported (or first seen)
        /// What the last look saw differ from `stamp`, not yet reported: it is once the
        /// next look sees the same.
        std::optional<DiskStamp> pending;
    };
    QFileSystemWatcher watcher_;
    QTimer checkTimer_;
    QTimer folderPoll_;
    std::map<QString, File> files_;  ///< by absolute path
};

}  // namespace irt::studio
