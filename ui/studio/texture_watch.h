// SPDX-License-Identifier: MIT
//
// TextureFileWatch: the image files of the open scene's textures, watched for another
// program's saves (a paint program writing the texture a look-development artist is
// trying). How the files are watched, and when one counts as changed, is PathWatch's and
// WatchedFile's (path_watch.h), shared with the watch on the scene's own file.
// The main window then has the viewport build the scene again: the texels are compared at
// the build (diffScenes), so only what the texture reaches is rendered again.
#pragma once

#include <QObject>
#include <QStringList>
#include <map>

#include "scene/description.h"
#include "studio/path_watch.h"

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

    struct File {
        QStringList textures;  ///< the textures that read it
        WatchedFile disk;
    };
    PathWatch watch_;
    std::map<QString, File> files_;  ///< by absolute path
};

}  // namespace irt::studio
