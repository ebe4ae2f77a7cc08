// SPDX-License-Identifier: MIT
//
// The main window's crash recovery: one recovery file per running studio (autosave writes
// it while there are unsaved changes, and removes it once there are none), the offer at
// start of a file that a studio no longer running left, and the end of a session under a
// signal (terminate), which writes the file at once and closes without asking.
#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QLockFile>
#include <QMessageBox>
#include <QSaveFile>
#include <QStandardPaths>

#include <optional>

#include "studio/annotations_dock.h"
#include "studio/main_window.h"
#include "util/error.h"

namespace irt::studio {
namespace {
/// Starts the recovery file's optional second line: the scene file's hash, in hex.
constexpr char kFileHashTag[] = "sha1:";
}  // namespace

QString MainWindow::recoveryDir() {
    QString dir = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation);
    QDir().mkpath(dir);
    return dir;
}

QString MainWindow::recoveryPath() {
    return recoveryDir() + QString("/recovery-%1.json").arg(QCoreApplication::applicationPid());
}

QString MainWindow::recoveryLockPath(qint64 pid) {
    return recoveryDir() + QString("/recovery-%1.lock").arg(pid);
}

QString MainWindow::leftRecoveryFile() {
    // Newest first. A file of a studio still running is its own: that process holds the
    // lock named after it. The one named after this process was left by a dead process
    // that had the same pid (this one has written nothing yet); recovery.json, by an
    // older studio, or work that could not be restored; recovery-kept-*.json, such work
    // when recovery.json was taken.
    const QDir dir(recoveryDir());
    const QStringList names =
        dir.entryList({"recovery-*.json", "recovery.json"}, QDir::Files, QDir::Time);
    for (const QString& name : names) {
        const QString path = dir.filePath(name);
        if (name == "recovery.json" || name.startsWith("recovery-kept-") || path == recoveryPath())
            return path;
        bool ok = false;
        const qint64 pid = name.mid(9, name.size() - 14).toLongLong(&ok);
        if (!ok)
            continue;
        QLockFile lock(recoveryLockPath(pid));
        if (lock.tryLock(0)) {  // no live owner (QLockFile takes over a dead one's lock)
            lock.unlock();
            return path;
        }
    }
    return QString();
}

void MainWindow::autosave() {
    // The start-up question may be about this very file (left by a dead process that had
    // this one's pid): it stays until answered.
    if (offeringRecovery_)
        return;
    // Text typed into a note and not applied yet is unsaved work too. It goes into the file
    // without becoming an edit, which would cut the user's typing into undo steps.
    const std::optional<Json> typed = annotationsDock_->uncommittedTextPatch();
    if (!doc_->isModified() && !typed) {
        // Saved, discarded (New, Open) or undone to the saved state: nothing to recover, and
        // a file left from before would offer the discarded work after a crash.
        QFile::remove(recoveryPath());
        return;
    }
    std::string text = doc_->scene().text();
    if (typed) {
        try {
            SceneDocument withTyped = doc_->scene();
            withTyped.apply(*typed);
            text = withTyped.text();
        } catch (const Error& e) {  // not expected: a note's text is any string
            logError(tr("autosave: the note's typed text is left out: %1").arg(e.what()));
        }
    }
    // The first line names the scene's file, so that textures resolve on recovery; for an
    // untitled scene, the folder they resolve against, ending in '/' (a studio started
    // elsewhere would otherwise read them from its own current folder).
    QSaveFile file(recoveryPath());
    if (!file.open(QIODevice::WriteOnly)) {
        logError(tr("autosave: cannot write %1").arg(recoveryPath()));
        return;
    }
    const QString first =
        doc_->filePath().isEmpty() ? doc_->textureFolder() + "/" : doc_->filePath();
    file.write((first + "\n").toUtf8());
    // Then what the file held when this session last read or wrote it: a restore then tells
    // a change another program made after the crash, which a save would replace unasked.
    if (!doc_->filePath().isEmpty() && !seenHash_.isEmpty())
        file.write(kFileHashTag + seenHash_.toHex() + "\n");
    file.write(QByteArray::fromStdString(text));
    if (!file.commit())
        logError(tr("autosave: cannot write %1").arg(recoveryPath()));
}

bool MainWindow::offerRecovery() {
    const QString left = leftRecoveryFile();
    if (left.isEmpty())
        return false;
    QFile file(left);
    if (!file.open(QIODevice::ReadOnly))
        return false;
    QString original = QString::fromUtf8(file.readLine()).trimmed();
    QByteArray text = file.readAll();
    file.close();
    QByteArray fileHash;  // none in the files of older studios
    if (text.startsWith(kFileHashTag)) {
        const qsizetype end = text.indexOf('\n');
        fileHash = QByteArray::fromHex(
            text.mid(qsizetype(sizeof kFileHashTag) - 1, end - qsizetype(sizeof kFileHashTag) + 1));
        text = end < 0 ? QByteArray() : text.mid(end + 1);
    }
    // An untitled scene: the folder its textures are relative to (empty from older studios:
    // the current one).
    QString untitledFolder;
    if (original.endsWith('/')) {
        untitledFolder = original;
        original.clear();
    }
    if (qEnvironmentVariableIsSet("IRT_STUDIO_NO_AUTOSAVE_PROMPT"))
        return false;
    offeringRecovery_ = true;
    auto answer = QMessageBox::question(
        this, tr("Recover unsaved changes"),
        tr("irt-studio did not close normally. Restore the unsaved changes to %1?")
            .arg(original.isEmpty() ? tr("an untitled scene") : original),
        QMessageBox::Yes | QMessageBox::Discard, QMessageBox::Yes);
    offeringRecovery_ = false;
    if (terminating_)
        return false;  // the session ended while asking: the file stays for the next start
    if (answer != QMessageBox::Yes) {
        QFile::remove(left);
        return false;
    }
    std::optional<SceneDocument> recovered;
    try {
        const std::filesystem::path where =
            original.isEmpty()
                ? std::filesystem::path((untitledFolder + "recovered.json").toStdString())
                : std::filesystem::path(original.toStdString());
        recovered.emplace(SceneDocument::parse(text.toStdString(), where));
    } catch (const Error& e) {
        // The work stays where it is, offered again at the next start: what stopped it (a
        // texture moved since, say) may be mended by then. A file named after this process
        // would go with this session's own autosaves: it takes the name older studios used.
        QString kept = left;
        if (left == recoveryPath()) {
            kept = recoveryDir() + "/recovery.json";
            if (QFile::exists(kept))  // that one is offered first, then this
                kept = recoveryDir() +
                       QString("/recovery-kept-%1.json").arg(QDateTime::currentMSecsSinceEpoch());
            if (!QFile::rename(left, kept))
                kept = left;
        }
        showError(tr("Cannot recover"), tr("%1\n\nThe unsaved changes are kept in %2.")
                                            .arg(QString::fromStdString(e.what()), kept));
        return false;
    }
    // The work is this session's now: its file stays until it is saved or discarded.
    if (left != recoveryPath()) {
        QFile::remove(recoveryPath());
        QFile::rename(left, recoveryPath());
    }
    doc_->restore(std::move(*recovered), original);
    logInfo(tr("Restored unsaved changes from %1").arg(left));
    if (!fileHash.isEmpty() && disk_.stamp.exists && disk_.stamp.hash != fileHash) {
        // Another program wrote the file since: the watch asks about it as about any
        // change, from the version the work was made on.
        DiskStamp madeOn;  // no size or times: the next look reads the file
        madeOn.exists = true;
        madeOn.hash = fileHash;
        disk_.stamp = madeOn;
        seenHash_ = fileHash;
        sceneWatch_->lookAgainSoon();
    }
    return true;
}

void MainWindow::terminate() {
    if (!offeringRecovery_)
        commitTyping();  // then the recovery file holds it too
    terminating_ = true;
    if (doc_->isModified()) {
        autosave();
        logInfo(tr("The session is ending: the unsaved changes are in %1 for the next start")
                    .arg(recoveryPath()));
    } else if (!offeringRecovery_) {
        QFile::remove(recoveryPath());  // edits undone since the last autosave
    }
    close();
}

}  // namespace irt::studio
