// SPDX-License-Identifier: MIT
#include "studio/main_window.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeyEvent>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QResizeEvent>
#include <QSettings>
#include <QStatusBar>
#include <QUndoStack>
#include <memory>

#include "image/image.h"
#include "studio/annotations_dock.h"
#include "studio/image_render.h"
#include "studio/lights_dock.h"
#include "studio/log_dock.h"
#include "studio/materials_dock.h"
#include "studio/path_watch.h"
#include "studio/paths_dock.h"
#include "studio/preview_renderer.h"
#include "studio/properties_dock.h"
#include "studio/scene_dock.h"
#include "studio/settings_dock.h"
#include "studio/stats_dock.h"
#include "studio/texture_watch.h"
#include "studio/textures_dock.h"
#include "studio/views_dock.h"
#include "studio/widgets.h"
#include "util/error.h"

namespace irt::studio {

namespace {

constexpr int kPreviewWidth = 480;

/// The platform's key for `key`, or `fallback` where it has none (Save As and
/// Preferences have none on Windows, KDE or plain X11, nor Quit on Windows).
QKeySequence standardOr(QKeySequence::StandardKey key, const QString& fallback) {
    const QList<QKeySequence> keys = QKeySequence::keyBindings(key);
    return keys.isEmpty() ? QKeySequence(fallback) : keys.first();
}

/// The preview label: keeps the last frame scaled to fit, aspect kept.
class PreviewLabel : public QLabel {
public:
    using QLabel::QLabel;
    void setFrame(const QImage& image) {
        frame_ = image;
        rescale();
    }

protected:
    void resizeEvent(QResizeEvent* e) override {
        QLabel::resizeEvent(e);
        rescale();
    }

private:
    void rescale() {
        if (!frame_.isNull())
            setPixmap(QPixmap::fromImage(
                frame_.scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation)));
    }
    QImage frame_;
};

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      doc_(new StudioDocument(this)),
      recoveryLock_(recoveryLockPath(QCoreApplication::applicationPid())) {
    qRegisterMetaType<RenderStats>();
    qRegisterMetaType<AnnotationFocus>();
    setObjectName("MainWindow");
    recoveryLock_.tryLock(0);  // a second window of this process finds it held: fine
    setAcceptDrops(true);
    setDockNestingEnabled(true);
    prefs_ = Preferences::load();

    preview_ = new PreviewLabel(tr("Rendering…"), this);
    preview_->setAlignment(Qt::AlignCenter);
    preview_->setMinimumSize(320, 240);
    preview_->setStyleSheet("background-color: #202020; color: #c0c0c0;");
    setCentralWidget(preview_);
    renderer_ = std::make_unique<PreviewRenderer>();
    imageRender_ = new ImageRender(this);
    connect(renderer_.get(), &PreviewRenderer::frameReady, this, &MainWindow::onPreviewFrame);
    connect(renderer_.get(), &PreviewRenderer::failed, this,
            [this](const QString& m) { logError(tr("preview: %1").arg(m)); });

    buildDocks();
    buildMenus();

    connect(doc_, &StudioDocument::changed, this, [this](bool cameraOnly) {
        Q_EMIT documentChanged(doc_->snapshot(), cameraOnly);
        requestPreview();
    });
    sceneWatch_ = new PathWatch(this);
    connect(sceneWatch_, &PathWatch::look, this, &MainWindow::checkSceneFile);
    // Texture files another program saves render again, as an edit of the texture would.
    textureWatch_ = new TextureFileWatch(this);
    connect(textureWatch_, &TextureFileWatch::changed, this,
            [this](const QStringList& rewritten, const QStringList& removed) {
                if (!rewritten.isEmpty())
                    logInfo(tr("The file of texture %1 changed on disk; the scene renders "
                               "with it again.")
                                .arg(rewritten.join(", ")));
                if (!removed.isEmpty())
                    logInfo(tr("The file of texture %1 is gone from disk; the scene renders "
                               "again once it is back.")
                                .arg(removed.join(", ")));
                Q_EMIT texturesChangedOnDisk();
                requestPreview();
            });
    connect(doc_, &StudioDocument::changed, this,
            [this](bool) { textureWatch_->watch(*doc_->snapshot()); });
    connect(doc_, &StudioDocument::reset, this, [this] {
        ColorEdit::abandonDialogs(this);
        textureWatch_->watch(*doc_->snapshot());
        watchSceneFile();
        lastRenderPath_.clear();  // Render Image proposes the new scene's own name
        if (statsDock_)
            statsDock_->forgetLastEdit();  // the last document's edit is not this one's
        Q_EMIT documentReplaced(doc_->snapshot());
        requestPreview();
        updateTitle();
        // The work that New, Open or a drop just discarded is not to be offered after a
        // crash before the next autosave tick (or ever, with autosave off). A restored
        // document is modified: its file stays.
        if (!offeringRecovery_ && !doc_->isModified())
            QFile::remove(recoveryPath());
    });
    connect(doc_, &StudioDocument::modifiedChanged, this, [this](bool) { updateTitle(); });
    connect(doc_, &StudioDocument::filePathChanged, this,
            [this](const QString&) { updateTitle(); });
    connect(doc_, &StudioDocument::errorOccurred, this, [this](const QString& m) {
        logError(m);
        statusBar()->showMessage(m, 8000);
    });
    connect(doc_, &StudioDocument::message, this, &MainWindow::logInfo);

    QSettings settings;
    restoreGeometry(settings.value("window/geometry").toByteArray());
    restoreState(settings.value("window/state").toByteArray());
    if (settings.value("window/state").isNull()) {
        // First run: the image gets most of the window; the docks keep to the sides.
        resize(1400, 900);
        QTimer::singleShot(0, this, [this] {  // once the window has its size
            resizeDocks(findChildren<QDockWidget*>(QStringLiteral("SceneDock")) +
                            findChildren<QDockWidget*>(QStringLiteral("PropertiesDock")),
                        {300, 320}, Qt::Horizontal);
            resizeDocks(findChildren<QDockWidget*>(QStringLiteral("LogDock")), {140}, Qt::Vertical);
            // The scene's tree over the annotations: it is what the user looks through most.
            resizeDocks(findChildren<QDockWidget*>(QStringLiteral("SceneDock")) +
                            findChildren<QDockWidget*>(QStringLiteral("AnnotationsDock")),
                        {420, 300}, Qt::Vertical);
        });
    }

    qApp->installEventFilter(this);  // the fields' undo keys (eventFilter)
    connect(&autosaveTimer_, &QTimer::timeout, this, &MainWindow::autosave);
    if (prefs_.autosaveSeconds > 0)
        autosaveTimer_.start(prefs_.autosaveSeconds * 1000);
    updateTitle();
    requestPreview();
}

MainWindow::~MainWindow() {
    // The document is a child, so ~QObject deletes it after this class is gone; its undo
    // stack then clears (cleanChanged → modifiedChanged) and must not reach this window.
    QObject::disconnect(doc_, nullptr, this, nullptr);
}

void MainWindow::buildDocks() {
    sceneDock_ = new SceneDock(doc_, this);
    propertiesDock_ = new PropertiesDock(doc_, this);
    materialsDock_ = new MaterialsDock(doc_, this);
    texturesDock_ = new TexturesDock(doc_, this);
    viewsDock_ = new ViewsDock(doc_, this);
    pathsDock_ = new PathsDock(doc_, this);
    lightsDock_ = new LightsDock(doc_, this);
    settingsDock_ = new SettingsDock(doc_, this);
    annotationsDock_ = new AnnotationsDock(doc_, this);
    statsDock_ = new StatsDock(this);
    logDock_ = new LogDock(this);
    viewMenu_ = new QMenu(tr("&View"), this);
    auto dock = [this](QWidget* w, const QString& title, const QString& name,
                       Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);  // saveState() keys docks by object name
        d->setWidget(w);
        addDockWidget(area, d);
        viewMenu_->addAction(d->toggleViewAction());
        return d;
    };
    auto* scene = dock(sceneDock_, tr("Scene"), "SceneDock", Qt::LeftDockWidgetArea);
    auto* annotations =
        dock(annotationsDock_, tr("Annotations"), "AnnotationsDock", Qt::LeftDockWidgetArea);
    auto* properties =
        dock(propertiesDock_, tr("Properties"), "PropertiesDock", Qt::RightDockWidgetArea);
    auto* materials =
        dock(materialsDock_, tr("Materials"), "MaterialsDock", Qt::RightDockWidgetArea);
    auto* textures = dock(texturesDock_, tr("Textures"), "TexturesDock", Qt::RightDockWidgetArea);
    auto* lights = dock(lightsDock_, tr("Lights"), "LightsDock", Qt::RightDockWidgetArea);
    auto* settings =
        dock(settingsDock_, tr("Camera and settings"), "SettingsDock", Qt::RightDockWidgetArea);
    auto* views = dock(viewsDock_, tr("Views"), "ViewsDock", Qt::LeftDockWidgetArea);
    auto* paths = dock(pathsDock_, tr("Camera paths"), "PathsDock", Qt::LeftDockWidgetArea);
    auto* stats = dock(statsDock_, tr("Render statistics"), "StatsDock", Qt::BottomDockWidgetArea);
    auto* log = dock(logDock_, tr("Log"), "LogDock", Qt::BottomDockWidgetArea);
    splitDockWidget(scene, annotations, Qt::Vertical);
    tabifyDockWidget(annotations, views);
    tabifyDockWidget(views, paths);
    annotations->raise();
    tabifyDockWidget(properties, materials);
    tabifyDockWidget(materials, textures);
    tabifyDockWidget(textures, lights);
    tabifyDockWidget(lights, settings);
    properties->raise();
    tabifyDockWidget(stats, log);
    log->raise();

    connect(sceneDock_, &SceneDock::objectSelected, this, [this](const QString& name) {
        propertiesDock_->showObject(name);
        annotationsDock_->setSelectedObject(name);
        Q_EMIT selectionChanged(name);
    });
    connect(annotationsDock_, &AnnotationsDock::objectNamed, this, &MainWindow::selectObject);
    connect(annotationsDock_, &AnnotationsDock::annotationSelected, this,
            &MainWindow::annotationSelected);
    auto lookThrough = [this](const CameraDesc& camera) {
        if (viewportInstalled_)
            Q_EMIT viewChosen(camera);  // the viewport flies there, then sets the camera
        else
            setCamera(camera);
    };
    connect(viewsDock_, &ViewsDock::viewChosen, this, lookThrough);
    connect(pathsDock_, &PathsDock::keyframeChosen, this, lookThrough);
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&New"), QKeySequence::New, this, [this] {
        if (maybeSave())
            doc_->newScene();
    });
    file->addAction(tr("&Open…"), QKeySequence::Open, this, [this] {
        if (!maybeSave())
            return;
        QString start = doc_->filePath().isEmpty() ? QDir::currentPath()
                                                   : QFileInfo(doc_->filePath()).absolutePath();
        QString path = QFileDialog::getOpenFileName(this, tr("Open scene"), start,
                                                    tr("Scenes (*.json);;All files (*)"));
        if (!path.isEmpty())
            openFile(path, false);
    });
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    rebuildRecentMenu();
    file->addSeparator();
    file->addAction(tr("&Save"), QKeySequence::Save, this, [this] {
        if (doc_->filePath().isEmpty()) {
            QString path = askSavePath(tr("Save scene"), QString(), {tr("Scenes (*.json)")});
            if (!path.isEmpty())
                saveFile(path);
        } else {
            saveFile(doc_->filePath());
        }
    });
    file->addAction(
        tr("Save &As…"), standardOr(QKeySequence::SaveAs, tr("Ctrl+Shift+S")), this, [this] {
            QString path =
                askSavePath(tr("Save scene as"), doc_->filePath(), {tr("Scenes (*.json)")});
            if (!path.isEmpty())
                saveFile(path);
        });
    file->addAction(tr("&Render Image…"), QKeySequence(tr("Ctrl+R")), this,
                    &MainWindow::askRenderImage);
    file->addAction(tr("&Export Viewport Image…"), QKeySequence(tr("Ctrl+E")), this, [this] {
        // Next to the scene, named after it, unless it has no file yet.
        const QFileInfo scene(doc_->filePath());
        const QString start = doc_->filePath().isEmpty()
                                  ? QString()
                                  : scene.dir().filePath(scene.completeBaseName() + ".png");
        QString path =
            askSavePath(tr("Export image"), start, {tr("PNG (*.png)"), tr("OpenEXR (*.exr)")});
        if (!path.isEmpty())
            exportImage(path);
    });
    file->addSeparator();
    file->addAction(tr("&Quit"), standardOr(QKeySequence::Quit, tr("Ctrl+Q")), this,
                    &QWidget::close);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
    // Every binding the platform has (Redo: Ctrl+Shift+Z and Ctrl+Y on X11), not only the
    // first, which setShortcut would take.
    undo->setShortcuts(QKeySequence::Undo);
    QAction* redo = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    // The Scene panel's object actions; their keys work in the panel's tree.
    edit->addAction(sceneDock_->duplicateAction());
    edit->addAction(sceneDock_->deleteAction());
    edit->addAction(sceneDock_->renameAction());
    edit->addSeparator();
    edit->addAction(tr("&Preferences…"), standardOr(QKeySequence::Preferences, tr("Ctrl+,")), this,
                    [this] {
                        PreferencesDialog dialog(prefs_, this);
                        if (dialog.exec() != QDialog::Accepted)
                            return;
                        prefs_ = dialog.preferences();
                        prefs_.save();
                        autosaveTimer_.stop();
                        if (prefs_.autosaveSeconds > 0)
                            autosaveTimer_.start(prefs_.autosaveSeconds * 1000);
                        Q_EMIT preferencesChanged(prefs_);
                        requestPreview();
                    });
    menuBar()->addMenu(viewMenu_);
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About irt-studio"), this, [this] {
        QMessageBox::about(this, tr("About irt-studio"),
                           tr("irt-studio: the workstation of irt, an interpolant ray tracer "
                              "after Bala, Dorsey and Teller (1999)."));
    });
}

void MainWindow::setViewport(QWidget* viewport) {
    renderer_->stop();
    viewportInstalled_ = true;
    setCentralWidget(viewport);  // deletes the preview label
    preview_ = nullptr;
    Q_EMIT documentReplaced(doc_->snapshot());
    Q_EMIT preferencesChanged(prefs_);
}

void MainWindow::requestPreview() {
    if (viewportInstalled_)
        return;
    renderer_->request(doc_->snapshot(), kPreviewWidth, prefs_.threads);
}

void MainWindow::onPreviewFrame(const QImage& image, std::shared_ptr<const Image> linear,
                                double ms) {
    if (viewportInstalled_)
        return;
    previewImage_ = image;
    shownImage_ = std::move(linear);
    static_cast<PreviewLabel*>(preview_)->setFrame(image);
    RenderStats stats;
    stats.renderer = tr("base preview");
    stats.frameMs = ms;
    stats.fps = ms > 0.0 ? 1000.0 / ms : 0.0;
    stats.width = image.width();
    stats.height = image.height();
    stats.pathFractions = {{tr("base"), 1.0}};
    stats.epsilon = prefs_.epsilon;
    stats.memoryBytes = double(image.width()) * image.height() * sizeof(glm::vec3);
    setRenderStats(stats);
    Q_EMIT previewFrameShown();
}

bool MainWindow::selectObject(const QString& objectName) {
    return sceneDock_->selectObject(objectName);
}

void MainWindow::setRenderStats(const RenderStats& stats) {
    statsDock_->setStats(stats);
}

void MainWindow::setDisplayedImage(std::shared_ptr<const Image> image) {
    shownImage_ = std::move(image);
}

bool MainWindow::setCamera(const CameraDesc& camera, int gesture) {
    return doc_->applyEdit(setValuePatch(doc_->json(), "/camera", cameraJson(camera)), tr("Camera"),
                           gesture ? QString("camera#%1").arg(gesture) : QString());
}

void MainWindow::logInfo(const QString& text) {
    logDock_->info(text);
}
void MainWindow::logError(const QString& text) {
    logDock_->error(text);
    Q_EMIT errorLogged(text);
}

void MainWindow::showError(const QString& title, const QString& text) {
    logError(text);
    // Window-modal and non-blocking: the scene stays usable behind it, and tests can run.
    auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setObjectName("errorBox");
    box->open();
}

void MainWindow::closeEvent(QCloseEvent* event) {
    // The render first: a No there should not come after the scene was saved or discarded.
    if (!terminating_ && imageRender_->running() &&
        QMessageBox::question(
            this, tr("Render in progress"), tr("An image is still rendering. Stop it and quit?"),
            QMessageBox::Yes | QMessageBox::No, QMessageBox::No) != QMessageBox::Yes) {
        event->ignore();
        return;
    }
    if (!terminating_ && !maybeSave()) {
        event->ignore();
        return;
    }
    imageRender_->cancel();
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    if (!terminating_)
        QFile::remove(recoveryPath());  // saved or discarded: nothing left to recover
    renderer_->stop();
    event->accept();
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
    const QEvent::Type type = event->type();
    if (type != QEvent::FocusIn && type != QEvent::ShortcutOverride)
        return QMainWindow::eventFilter(watched, event);
    // A note's text field: its own undo while it has typing to undo, the scene's after
    // (once applied, the field starts a fresh history).
    if (auto* text = qobject_cast<QPlainTextEdit*>(watched);
        text && type == QEvent::ShortcutOverride && isAncestorOf(text)) {
        auto* key = static_cast<QKeyEvent*>(event);
        if ((key->matches(QKeySequence::Undo) && !text->document()->isUndoAvailable()) ||
            (key->matches(QKeySequence::Redo) && !text->document()->isRedoAvailable()))
            return true;  // left unaccepted: the Edit menu's action takes the key
        return QMainWindow::eventFilter(watched, event);
    }
    auto* widget = qobject_cast<QWidget*>(watched);
    QLineEdit* line = qobject_cast<QLineEdit*>(watched);
    auto* spin = qobject_cast<QAbstractSpinBox*>(watched);
    if (spin)
        line = spin->findChild<QLineEdit*>();
    if (!line || !widget || !isAncestorOf(widget))
        return QMainWindow::eventFilter(watched, event);
    if (type == QEvent::FocusIn) {
        // What a field shows when it takes the focus is the scene's (or it is no edit at all),
        // and so is what it shows once it has committed: from there on its typing is new.
        line->setModified(false);
        if (!widget->property("irtUndoKeys").toBool()) {
            widget->setProperty("irtUndoKeys", true);
            auto committed = [line] { line->setModified(false); };
            if (spin)
                connect(spin, &QAbstractSpinBox::editingFinished, line, committed);
            else
                connect(line, &QLineEdit::editingFinished, line, committed);
        }
        return QMainWindow::eventFilter(watched, event);
    }
    auto* key = static_cast<QKeyEvent*>(event);
    if ((key->matches(QKeySequence::Undo) || key->matches(QKeySequence::Redo)) &&
        !line->isModified())
        return true;  // left unaccepted: the Edit menu's action takes the key
    return QMainWindow::eventFilter(watched, event);
}

}  // namespace irt::studio
