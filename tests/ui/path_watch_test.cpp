// SPDX-License-Identifier: MIT
//
// WatchedFile, the rule the scene-file and texture watches share: a change is reported
// once two looks in a row agree on it (a file half written is not), a rewrite with the
// same bytes is none, a file gone is reported once, and one back with its old bytes is
// told apart from one back with others. The looks are called directly here, so no timing
// of the file system's notices is involved.
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include "studio/path_watch.h"

using irt::studio::WatchedFile;
using Seen = WatchedFile::Seen;

namespace {

/// Writes `bytes` 20 ms after the last write. A file's times move by the kernel's clock
/// tick (a few ms), so a same-size rewrite straight after another keeps its times, and only
/// its bytes tell it apart; the watch's looks come 250 ms after a write's notice, past it.
bool write(const QString& path, const QByteArray& bytes) {
    QTest::qWait(20);
    QFile f(path);
    return f.open(QIODevice::WriteOnly | QIODevice::Truncate) && f.write(bytes) == bytes.size();
}

}  // namespace

class PathWatchTest : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    QString path_;

private Q_SLOTS:
    void init() {
        path_ = dir_.filePath("file.json");
        QVERIFY(write(path_, "first"));
    }

    void aChangeCountsOnceTwoLooksAgree() {
        WatchedFile f = WatchedFile::of(path_);
        QCOMPARE(f.look(path_), Seen::Nothing);
        QVERIFY(write(path_, "second"));
        QCOMPARE(f.look(path_), Seen::Unsettled);
        QCOMPARE(f.look(path_), Seen::Rewritten);
        QCOMPARE(f.look(path_), Seen::Nothing);  // reported once
    }

    void aFileStillBeingWrittenIsNotReportedHalfDone() {
        WatchedFile f = WatchedFile::of(path_);
        QVERIFY(write(path_, "{\"half"));
        QCOMPARE(f.look(path_), Seen::Unsettled);
        QVERIFY(write(path_, "{\"half\": \"and the rest\"}"));
        QCOMPARE(f.look(path_), Seen::Unsettled);  // the two looks disagree
        QCOMPARE(f.look(path_), Seen::Rewritten);
    }

    void theSameBytesWrittenAgainAreNoChange() {
        WatchedFile f = WatchedFile::of(path_);
        QVERIFY(write(path_, "first"));
        QCOMPARE(f.look(path_), Seen::Nothing);
        QCOMPARE(f.look(path_), Seen::Nothing);
        // Written and put back between two looks: nothing to report either.
        QVERIFY(write(path_, "other"));
        QCOMPARE(f.look(path_), Seen::Unsettled);
        QVERIFY(write(path_, "first"));
        QCOMPARE(f.look(path_), Seen::Nothing);
        QCOMPARE(f.look(path_), Seen::Nothing);
    }

    void aFileGoneAndBackIsToldApartByItsBytes() {
        WatchedFile f = WatchedFile::of(path_);
        QVERIFY(QFile::remove(path_));
        QCOMPARE(f.look(path_), Seen::Unsettled);
        QCOMPARE(f.look(path_), Seen::Removed);
        QCOMPARE(f.look(path_), Seen::Nothing);  // still gone: said once
        QVERIFY(write(path_, "first"));
        QCOMPARE(f.look(path_), Seen::Unsettled);
        QCOMPARE(f.look(path_), Seen::Restored);
        QVERIFY(QFile::remove(path_));
        QCOMPARE(f.look(path_), Seen::Unsettled);
        QCOMPARE(f.look(path_), Seen::Removed);
        QVERIFY(write(path_, "another"));
        QCOMPARE(f.look(path_), Seen::Unsettled);
        QCOMPARE(f.look(path_), Seen::Rewritten);
    }

    void aFileMissingWhenWatchingBeganIsReportedWhenItComes() {
        const QString later = dir_.filePath("later.json");
        WatchedFile f = WatchedFile::of(later);
        QCOMPARE(f.look(later), Seen::Nothing);
        QVERIFY(write(later, "new"));
        QCOMPARE(f.look(later), Seen::Unsettled);
        QCOMPARE(f.look(later), Seen::Rewritten);
    }
};

QTEST_GUILESS_MAIN(PathWatchTest)
#include "path_watch_test.moc"
