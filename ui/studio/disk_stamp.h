// SPDX-License-Identifier: MIT
//
// What a file on disk held when the studio last looked at it, for WatchedFile (path_watch.h),
// which the watches on the open scene's file and its texture files share: the hash of its
// bytes decides "changed"; its size and times, which a write always moves, spare reading a
// file that was not written.
#pragma once

#include <QByteArray>
#include <QDateTime>
#include <QFileInfo>
#include <QString>
#include <optional>

namespace irt::studio {

struct DiskStamp {
    bool exists = false;
    qint64 size = -1;
    QDateTime modified;  ///< what a program may set back (touch -r, cp -p)
    QDateTime changed;   ///< the inode's change time, which no program sets
    QByteArray hash;

    static DiskStamp of(const QFileInfo& info, QByteArray hash);
    /// The file exists with the size and times recorded: it was not written since.
    bool untouched(const QFileInfo& info) const;
};

/// The SHA-1 of the file's bytes; none when it cannot be read.
std::optional<QByteArray> fileHash(const QString& path);

}  // namespace irt::studio
