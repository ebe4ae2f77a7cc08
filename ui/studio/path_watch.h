// SPDX-License-Identifier: MIT
//
// Files on disk watched for another program's writes: the open scene's file (MainWindow)
// and its texture files (TextureFileWatch) share the watching (PathWatch) and the rule for
// when a file counts as changed (WatchedFile).
//
// PathWatch watches each file, its folder (a save by rename ends a watch on the file alone)
// and the folder's parent (which sees the folder renamed away or replaced). Every watch is
// made afresh before each look, since a file or folder replaced by a rename keeps its path
// in the watcher but not its watch; while a folder is missing, a look every 2 s finds it
// back. A burst of changes (a save in steps) is looked at 250 ms after the last of it, or
// 1 s after its first; the look that confirms a change comes 250 ms after the one that saw
// it. Symbolic links are followed, chains of them too: each file or folder on the way is
// watched the same way. A file that cannot be read is looked at again every 2 s.
#pragma once

#include <QElapsedTimer>
#include <QFileSystemWatcher>
#include <QObject>
#include <QStringList>
#include <QTimer>
#include <optional>

#include "studio/disk_stamp.h"

namespace irt::studio {

class PathWatch : public QObject {
    Q_OBJECT
public:
    explicit PathWatch(QObject* parent = nullptr);

    /// Watches these files (absolute paths) from now on, in place of those before, each
    /// watch made afresh (a file just replaced by a rename, a save's, has a new one). A look
    /// already due still comes.
    void setFiles(const QStringList& files);
    const QStringList& files() const { return files_; }
    /// Asks for another look in 250 ms, which notices do not put off: a file that a look saw
    /// change is reported only once the next look agrees (WatchedFile::look), which no
    /// change on disk may come to ask for.
    void lookAgainSoon();
    /// Asks for another look in 2 s: a file that could not be read may become readable with
    /// no notice (a link's target in an unwatched folder, an I/O error that passes).
    void lookAgainLater() { retryPoll_.start(); }

Q_SIGNALS:
    /// A watched file, its folder or the folder's parent changed, or a missing folder is
    /// looked for again: look at the files. The watches are made afresh just before.
    void look();

private:
    /// The longest a burst of notices holds its look off.
    static constexpr qint64 kMaxDelayMs = 1000;
    /// The longest chain of symbolic links followed.
    static constexpr int kMaxLinks = 8;

    void lookSoon();
    /// Watches exactly the files that exist, their folders and the folders' parents (and
    /// those that symbolic links lead to), each watch made afresh; polls while a folder is
    /// missing.
    void rearm();

    QFileSystemWatcher watcher_;
    QTimer lookTimer_;     ///< one look for a burst of changes
    QElapsedTimer burst_;  ///< since the first notice of the burst lookTimer_ waits out
    QTimer folderPoll_;    ///< looks again while a file's folder is gone
    QTimer confirmTimer_;  ///< lookAgainSoon
    QTimer retryPoll_;     ///< lookAgainLater
    QStringList files_;
};

/// A watched file: what it held when its last change was reported (or when watching
/// began), and what a look saw that is not reported yet. A change counts once two looks in
/// a row agree on it, so a file half written when first looked at is not reported until its
/// writer is done.
struct WatchedFile {
    enum class Seen {
        Nothing,     ///< as reported
        Unreadable,  ///< exists but cannot be read: look again later (lookAgainLater)
        Unsettled,   ///< changed: reported once the next look agrees (lookAgainSoon)
        Rewritten,   ///< holds other bytes than reported
        Removed,     ///< gone
        Restored,    ///< back after it was reported gone, with the bytes it had before
    };

    DiskStamp stamp;  ///< exists = false while it is reported gone; the hash stays
    std::optional<DiskStamp> pending;

    /// What the file at `path` holds now, as the state to report changes from.
    static WatchedFile of(const QString& path);
    /// Looks at the file at `path`.
    Seen look(const QString& path);
};

}  // namespace irt::studio
