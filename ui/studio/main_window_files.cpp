// SPDX-License-Identifier: MIT
//
// The main window's files: open, save (typing committed first), export, the save dialog,
// the question about unsaved changes, the recent files, a file dropped on the window, and
// the watch on the open scene's file, which asks whether to reload it when another program
// changes it.
#include <QAbstractItemView>
#include <QAbstractSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFileSystemWatcher>
#include <QGuiApplication>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QStatusBar>
#include <optional>

#include "image/image.h"
#include "studio/annotations_dock.h"
#include "studio/main_window.h"
#include "util/error.h"

namespace irt::studio {

namespace {
constexpr int kMaxRecent = 8;

/// The wait cursor while a file is read or written on the GUI thread.
struct BusyCursor {
    BusyCursor() { QGuiApplication::setOverrideCursor(Qt::WaitCursor); }
    ~BusyCursor() { QGuiApplication::restoreOverrideCursor(); }
    BusyCursor(const BusyCursor&) = delete;
    BusyCursor& operator=(const BusyCursor&) = delete;
};

/// The item view (a list, the scene tree) whose in-place editor `field` is, if it is one.
QAbstractItemView* editorOwner(QWidget* field) {
    QWidget* viewport = field ? field->parentWidget() : nullptr;
    auto* view = qobject_cast<QAbstractItemView*>(viewport ? viewport->parentWidget() : nullptr);
    return view && view->viewport() == viewport ? view : nullptr;
}
}  // namespace

bool MainWindow::openFile(const QString& path, bool askToSave) {
    if (askToSave && !maybeSave())
        return false;
    QString error;
    bool opened;
    {
        BusyCursor busy;
        opened = doc_->open(QFileInfo(path).absoluteFilePath(), &error);
    }
    if (!opened) {
        // A recent file that has gone (moved, deleted) leaves the list.
        if (!QFileInfo::exists(path))
            removeRecent(QFileInfo(path).absoluteFilePath());
        showError(tr("Cannot open scene"), error);
        return false;
    }
    addRecent(QFileInfo(path).absoluteFilePath());
    return true;
}

bool MainWindow::openOnStart(const QString& path, bool recovered) {
    const QString restored = doc_->filePath();
    if (recovered && !restored.isEmpty() &&
        QFileInfo(restored).canonicalFilePath() == QFileInfo(path).canonicalFilePath())
        return true;
    return openFile(path, recovered);
}

void MainWindow::commitTyping() {
    annotationsDock_->commitText();
    // A number or a name typed into a panel's field and not entered yet: the field takes it
    // as it would on Enter, and keeps the focus.
    QWidget* field = focusWidget();  // this window's, whether or not it is active
    if (QAbstractItemView* view = editorOwner(field)) {
        // A name typed into a list's or the scene tree's in-place editor: committed as
        // Enter would, editor closed. A list's rename is queued behind its item change, so
        // that the list it rebuilds is not the one emitting: deliver it now.
        QMetaObject::invokeMethod(view, "commitData", Qt::DirectConnection, Q_ARG(QWidget*, field));
        QMetaObject::invokeMethod(
            view, "closeEditor", Qt::DirectConnection, Q_ARG(QWidget*, field),
            Q_ARG(QAbstractItemDelegate::EndEditHint, QAbstractItemDelegate::NoHint));
        QCoreApplication::sendPostedEvents(view, QEvent::MetaCall);
    } else if (auto* spin = qobject_cast<QAbstractSpinBox*>(field)) {
        spin->interpretText();
    } else if (auto* line = qobject_cast<QLineEdit*>(field); line && line->isModified()) {
        line->setModified(false);
        Q_EMIT line->editingFinished();
    }
}

bool MainWindow::replacesAnUnseenChange(const QString& path) {
    // The watch asks about another program's write only once two looks agree on it (some
    // 500 ms); a save in that time would replace it unasked. A change the user was asked
    // about (kept, or open in the question now) has been seen.
    if (reloadBox_ || doc_->filePath().isEmpty() ||
        QFileInfo(path).absoluteFilePath() != QFileInfo(doc_->filePath()).absoluteFilePath())
        return false;
    const std::optional<QByteArray> now = fileHash(path);
    if (!now || *now == disk_.stamp.hash)
        return false;
    // This question is about the change: the watch, whose looks go on meanwhile, does not
    // ask about it too.
    askingBeforeSave_ = true;
    const auto answer = QMessageBox::question(
        this, tr("Scene changed on disk"),
        tr("Another program changed %1 since it was opened or saved here. Replace it with "
           "this version?")
            .arg(QFileInfo(path).fileName()),
        QMessageBox::Save | QMessageBox::Cancel, QMessageBox::Cancel);
    askingBeforeSave_ = false;
    if (answer == QMessageBox::Save)
        return false;
    // Not replaced: the file holds another version than this one, as after Keep This
    // Version, and the watch takes the file as it is now.
    disk_ = WatchedFile::of(doc_->filePath());
    seenHash_ = disk_.stamp.hash;
    doc_->setFileChanged();
    return true;
}

bool MainWindow::saveFile(const QString& path) {
    commitTyping();  // what was typed is part of what is saved
    if (replacesAnUnseenChange(path))
        return false;
    QString error;
    bool saved;
    {
        BusyCursor busy;
        saved = doc_->saveAs(QFileInfo(path).absoluteFilePath(), &error);
    }
    if (!saved) {
        showError(tr("Cannot save scene"), error);
        return false;
    }
    QFile::remove(recoveryPath());
    addRecent(QFileInfo(path).absoluteFilePath());
    watchSceneFile();  // the file holds this scene now: no question about it
    return true;
}

bool MainWindow::exportImage(const QString& path) {
    if (!shownImage_) {
        showError(tr("Cannot export image"), tr("No image has been rendered yet."));
        return false;
    }
    try {
        BusyCursor busy;
        writeImage(*shownImage_, path.toStdString());
    } catch (const Error& e) {
        showError(tr("Cannot export image"), QString::fromStdString(e.what()));
        return false;
    }
    logInfo(tr("Exported %1").arg(path));
    return true;
}

QString MainWindow::askSavePath(const QString& title, const QString& start,
                                const QStringList& filters) {
    // "PNG (*.png)" -> "png".
    auto suffixOf = [](const QString& filter) {
        const qsizetype star = filter.indexOf(QLatin1String("*."));
        if (star < 0)
            return QString();
        QString suffix = filter.mid(star + 2);
        const qsizetype end = suffix.indexOf(QRegularExpression(QStringLiteral("[ );]")));
        return end < 0 ? suffix : suffix.left(end);
    };
    QFileDialog dialog(this, title, start);
    dialog.setObjectName(QStringLiteral("saveDialog"));
    dialog.setAcceptMode(QFileDialog::AcceptSave);
    dialog.setNameFilters(filters);
    dialog.setDefaultSuffix(suffixOf(filters.value(0)));
    connect(&dialog, &QFileDialog::filterSelected, &dialog,
            [&](const QString& filter) { dialog.setDefaultSuffix(suffixOf(filter)); });
    if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty())
        return QString();
    return dialog.selectedFiles().first();
}

bool MainWindow::maybeSave() {
    // Text typed into a note and not applied is unsaved work too.
    if (!terminating_)
        commitTyping();
    if (!doc_->isModified())
        return true;
    const QString path = doc_->filePath();
    auto answer = QMessageBox::question(
        this, tr("Unsaved changes"),
        path.isEmpty()
            ? tr("The untitled scene has unsaved changes. Save them first?")
            : tr("%1 has unsaved changes. Save them first?").arg(QFileInfo(path).fileName()),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    // The session ended while asking (terminate: the recovery file holds the changes, and
    // the question returned no answer): neither save nor go on.
    if (terminating_ || answer == QMessageBox::Cancel)
        return false;
    if (answer == QMessageBox::Discard)
        return true;
    if (path.isEmpty()) {
        const QString chosen = askSavePath(tr("Save scene"), QString(), {tr("Scenes (*.json)")});
        return !chosen.isEmpty() && saveFile(chosen);
    }
    return saveFile(path);
}

void MainWindow::updateTitle() {
    QString name =
        doc_->filePath().isEmpty() ? tr("untitled") : QFileInfo(doc_->filePath()).fileName();
    setWindowTitle(QString("%1%2 — irt-studio").arg(name, doc_->isModified() ? "*" : ""));
}

void MainWindow::addRecent(const QString& path) {
    QSettings s;
    QStringList recent = s.value("recentFiles").toStringList();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > kMaxRecent) recent.removeLast();
    s.setValue("recentFiles", recent);
    rebuildRecentMenu();
}

void MainWindow::removeRecent(const QString& path) {
    QSettings s;
    QStringList recent = s.value("recentFiles").toStringList();
    if (recent.removeAll(path) == 0)
        return;
    s.setValue("recentFiles", recent);
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
    recentMenu_->clear();
    const QStringList recent = QSettings().value("recentFiles").toStringList();
    for (const QString& path : recent)
        recentMenu_->addAction(QFileInfo(path).fileName(), this, [this, path] { openFile(path); })
            ->setToolTip(path);
    recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::watchSceneFile() {
    if (reloadBox_) {
        // Opened or saved since it asked (from a dialog that was open already): the file
        // holds what the studio has now, and the question no longer applies.
        reloadBox_->disconnect(this);
        reloadBox_->close();
    }
    const QString path = doc_->filePath();
    disk_ = path.isEmpty() ? WatchedFile() : WatchedFile::of(path);
    seenHash_ = disk_.stamp.hash;
    sceneWatch_->setFiles(path.isEmpty() ? QStringList() : QStringList{path});
}

void MainWindow::checkSceneFile() {
    const QString path = doc_->filePath();
    if (path.isEmpty() || terminating_)
        return;
    switch (disk_.look(path)) {
        case WatchedFile::Seen::Nothing:
            break;
        case WatchedFile::Seen::Restored:
            // The same bytes back: nothing to ask. It still counts as unsaved: the removal
            // made it so, and so may a Keep This Version before it.
            logInfo(tr("%1 is back on disk as it was.").arg(path));
            break;
        case WatchedFile::Seen::Unsettled:
            sceneWatch_->lookAgainSoon();
            break;
        case WatchedFile::Seen::Unreadable:
            sceneWatch_->lookAgainLater();
            break;
        case WatchedFile::Seen::Removed: {
            // The studio holds the only copy now: closing must ask.
            doc_->setFileChanged();
            const QString text =
                tr("%1 was removed or renamed on disk; Save writes it again.").arg(path);
            logInfo(text);
            statusBar()->showMessage(text, 8000);
            break;
        }
        case WatchedFile::Seen::Rewritten:
            if (!reloadBox_ && !askingBeforeSave_)
                askToReload();
            break;
    }
}

void MainWindow::askToReload() {
    // What was typed and not entered yet is unsaved work too, and the question is about to
    // take the focus from it.
    commitTyping();
    const QString path = doc_->filePath();
    const QString name = QFileInfo(path).fileName();
    const bool modified = doc_->isModified();
    const QString text =
        modified ? tr("Another program changed %1. Reload it, and lose the changes made here "
                      "since it was last saved? If you keep this version, Save replaces the "
                      "file with it.")
                       .arg(name)
                 : tr("Another program changed %1. Reload it? If you keep this version, it "
                      "counts as unsaved, and Save replaces the file with it.")
                       .arg(name);
    auto* box = new QMessageBox(QMessageBox::Question, tr("Scene changed on disk"), text,
                                QMessageBox::NoButton, this);
    box->setObjectName(QStringLiteral("sceneChangedBox"));
    QPushButton* reload = box->addButton(tr("&Reload"), QMessageBox::AcceptRole);
    QPushButton* keep = box->addButton(tr("&Keep This Version"), QMessageBox::RejectRole);
    reload->setObjectName(QStringLiteral("reload"));
    keep->setObjectName(QStringLiteral("keep"));
    box->setDefaultButton(modified ? keep : reload);
    box->setEscapeButton(keep);
    box->setAttribute(Qt::WA_DeleteOnClose);
    reloadBox_ = box;
    connect(box, &QMessageBox::finished, this, [this, box, reload, path, name] {
        reloadBox_ = nullptr;  // answered: a change from now on asks again
        if (doc_->filePath() != path)
            return;  // another scene is open by now: the answer was about the last one
        // A file that does not load shows why, and the scene stays as it is here.
        if (box->clickedButton() == reload && openFile(path, false))
            return;
        seenHash_ = disk_.stamp.hash;  // the version asked about
        doc_->setFileChanged();
        logInfo(tr("Kept this version of %1; the file on disk holds another.").arg(name));
    });
    box->open();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
    const auto urls = event->mimeData()->urls();
    if (urls.size() == 1 && urls.first().isLocalFile())
        event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
    const auto urls = event->mimeData()->urls();
    if (urls.size() == 1 && urls.first().isLocalFile()) {
        event->acceptProposedAction();
        openFile(urls.first().toLocalFile());
    }
}

}  // namespace irt::studio
