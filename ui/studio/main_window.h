// SPDX-License-Identifier: MIT
//
// MainWindow: the studio's shell. It owns the StudioDocument and arranges the panels
// around a central area: Scene, Properties, Materials, Textures, Lights, Camera and settings,
// Annotations, Views, Camera paths, Render statistics and Log as dock widgets whose layout
// QSettings remembers, and the File and Edit menus (open, save, recent files, autosave with crash
// recovery, rendering an image to a file, exporting the viewport's, undo and redo, preferences),
// and a watch on the open scene's file that asks whether to reload it when another program changes
// it. The central area shows a base-renderer preview until the interactive viewport is installed
// with setViewport(); the viewport then talks to the window only through the signals and slots
// below.
#pragma once

#include <QLabel>
#include <QLockFile>
#include <QMainWindow>
#include <QMessageBox>
#include <QPointer>
#include <QTimer>
#include <memory>

#include "image/image.h"
#include "studio/document.h"
#include "studio/path_watch.h"
#include "studio/preferences.h"
#include "studio/viewport_link.h"

class QMenu;

namespace irt::studio {

class SceneDock;
class PropertiesDock;
class MaterialsDock;
class TexturesDock;
class ViewsDock;
class PathsDock;
class LightsDock;
class SettingsDock;
class AnnotationsDock;
class StatsDock;
class LogDock;
class PreviewRenderer;
class ImageRender;
class TextureFileWatch;
struct ImageRenderSettings;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    StudioDocument* document() { return doc_; }
    SceneDock* sceneDock() const { return sceneDock_; }
    MaterialsDock* materialsDock() const { return materialsDock_; }
    TexturesDock* texturesDock() const { return texturesDock_; }
    ViewsDock* viewsDock() const { return viewsDock_; }
    PathsDock* pathsDock() const { return pathsDock_; }
    LightsDock* lightsDock() const { return lightsDock_; }
    SettingsDock* settingsDock() const { return settingsDock_; }
    AnnotationsDock* annotationsDock() const { return annotationsDock_; }
    StatsDock* statsDock() const { return statsDock_; }
    LogDock* logDock() const { return logDock_; }
    const Preferences& preferences() const { return prefs_; }

    /// Installs the interactive viewport as the central widget (the window takes
    /// ownership) and stops the preview renderer.
    void setViewport(QWidget* viewport);

    /// Opens `path` (asking about unsaved changes first when `askToSave`). A bad file
    /// shows its error in a message box and the log, and the open scene stays as it was.
    bool openFile(const QString& path, bool askToSave = true);
    bool saveFile(const QString& path);
    /// Writes the image last shown (viewport or preview) as PNG or EXR.
    bool exportImage(const QString& path);
    /// File ▸ Render Image: asks for the size, renderer, ε and file (the scene's settings by
    /// default), then renderImage().
    void askRenderImage();
    /// Renders the scene as it is now to a file, on a thread of its own, with a progress
    /// dialog that can cancel it (named "renderProgress"); the log and status bar say how it
    /// ended, an error box why it failed. False, doing nothing, for settings with a problem
    /// or while another such render runs.
    bool renderImage(const ImageRenderSettings& settings);
    ImageRender* imageRender() const { return imageRender_; }
    /// Asks where to save, starting at `start`: a name typed without an extension gets the
    /// selected filter's (the first of "PNG (*.png)" is "png"), and the dialog asks before
    /// replacing a file of the name so completed. Empty when cancelled.
    QString askSavePath(const QString& title, const QString& start, const QStringList& filters);
    /// The recovery file autosave writes to: one per process (recovery-PID.json), so
    /// that two studios never write or remove each other's.
    static QString recoveryPath();
    /// The folder of the recovery files.
    static QString recoveryDir();
    /// The lock a running studio holds (recovery-PID.lock): its file is not left over.
    static QString recoveryLockPath(qint64 pid);
    /// The newest recovery file that no running studio owns (empty: none).
    static QString leftRecoveryFile();
    /// Writes the recovery file now (when there are unsaved changes).
    void autosave();
    /// Offers to restore the newest recovery file left by a crash (another one waits for
    /// the next start); true if one was restored.
    bool offerRecovery();
    /// Opens the scene named on the command line, after offerRecovery (`recovered`: it
    /// restored work). Restored work of that very file stays as it is; restored work of
    /// another scene is replaced only once the user has said whether to save it. True when
    /// `path`'s scene is open.
    bool openOnStart(const QString& path, bool recovered);
    /// The session is ending (TerminationWatcher): writes the recovery file now and closes
    /// without asking about unsaved changes, keeping that file for the next start (with
    /// nothing unsaved, a recovery file left from earlier goes, as on a normal close, unless
    /// offerRecovery is asking about it). A dialog open meanwhile changes nothing.
    void terminate();
    bool isTerminating() const { return terminating_; }

Q_SIGNALS:
    /// An error went to the log (and, for showError, to a message box too).
    void errorLogged(const QString& text);
    /// The scene changed (edit, undo, redo); cameraOnly when only the camera did.
    void documentChanged(std::shared_ptr<const irt::SceneDescription> scene, bool cameraOnly);
    /// Another document is open (open, new, recovery; and the first one the viewport
    /// sees): nothing of the last one's rendering carries over.
    void documentReplaced(std::shared_ptr<const irt::SceneDescription> scene);
    /// The selected object's display name (empty: none).
    void selectionChanged(const QString& objectName);
    /// An annotation was selected: fly to its view, highlight its pin.
    void annotationSelected(const irt::studio::AnnotationFocus& focus);
    /// A saved view was chosen in the Views panel: fly there (the viewport makes the camera
    /// move an undoable edit when it arrives).
    void viewChosen(const irt::CameraDesc& camera);
    void preferencesChanged(const irt::studio::Preferences& prefs);
    /// The preview rendered a frame (used by --screenshot before the viewport exists).
    void previewFrameShown();
    /// Another program changed the file of one of the scene's textures: the scene must be
    /// built again (the viewport then keeps what the new texels do not reach).
    void texturesChangedOnDisk();

public Q_SLOTS:
    /// Selects an object by display name (a pick in the viewport). False when no object
    /// has that name.
    bool selectObject(const QString& objectName);
    /// Shows a frame's statistics in the Render statistics panel.
    void setRenderStats(const irt::studio::RenderStats& stats);
    /// The image the viewport shows now, for File ▸ Export Viewport Image.
    void setDisplayedImage(std::shared_ptr<const irt::Image> image);
    /// Sets the scene camera as an undoable edit; edits with the same gesture merge.
    bool setCamera(const irt::CameraDesc& camera, int gesture = 0);
    void logInfo(const QString& text);
    void logError(const QString& text);
    /// Logs `text` as an error and shows it in a window-modal box that does not block (the
    /// scene stays usable behind it); the box is named "errorBox".
    void showError(const QString& title, const QString& text);

protected:
    void closeEvent(QCloseEvent* event) override;
    /// Ctrl+Z and Ctrl+Shift+Z in a text or number field of this window: the field's own
    /// undo while it holds typing not yet committed, the scene's once it has none (after
    /// Enter, or as soon as it has the focus; in a note's text, once its typing is undone or
    /// applied). Qt's fields take both keys for themselves.
    bool eventFilter(QObject* watched, QEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void buildDocks();
    void buildMenus();
    bool maybeSave();
    /// Makes what was typed and not entered yet part of the scene: a note's text, and the
    /// field that has the focus (before saving, asking about unsaved changes, or ending).
    void commitTyping();
    void updateTitle();
    void addRecent(const QString& path);
    void removeRecent(const QString& path);
    void rebuildRecentMenu();
    /// Watches the open scene's file (PathWatch: the file, its folder and the folder's
    /// parent), and remembers what the file holds now.
    /// Whether saving to `path` would replace another program's change to the scene's file
    /// that the user was not asked about yet, and the user said not to (asked here).
    bool replacesAnUnseenChange(const QString& path);
    void watchSceneFile();
    /// The scene's file or its folder changed on disk: if the file no longer holds what it
    /// held when opened, saved or last asked about, asks whether to reload it (askToReload).
    /// A file that has gone is said in the log and the status bar. A change counts once two
    /// looks agree on it (WatchedFile), so a file half written is not asked about.
    void checkSceneFile();
    /// A window-modal box that does not block, named "sceneChangedBox", with buttons named
    /// "reload" and "keep". Keep is the default when there are unsaved changes, and keeping
    /// this version makes the scene unsaved, since the file no longer holds it.
    void askToReload();
    void requestPreview();
    void onPreviewFrame(const QImage& image, std::shared_ptr<const Image> linear, double ms);

    StudioDocument* doc_;
    Preferences prefs_;
    SceneDock* sceneDock_;
    PropertiesDock* propertiesDock_;
    MaterialsDock* materialsDock_;
    TexturesDock* texturesDock_;
    ViewsDock* viewsDock_;
    PathsDock* pathsDock_;
    LightsDock* lightsDock_;
    SettingsDock* settingsDock_;
    AnnotationsDock* annotationsDock_;
    StatsDock* statsDock_ = nullptr;
    LogDock* logDock_;
    QMenu* recentMenu_ = nullptr;
    QMenu* viewMenu_ = nullptr;
    QLabel* preview_ = nullptr;
    std::unique_ptr<PreviewRenderer> renderer_;
    ImageRender* imageRender_;
    QString lastRenderPath_;  ///< the file Render Image wrote last (the next one's default)
    QImage previewImage_;
    std::shared_ptr<const Image> shownImage_;
    QTimer autosaveTimer_;
    bool askingBeforeSave_ = false;  ///< replacesAnUnseenChange's question is open
    WatchedFile disk_;  ///< what the scene's file held when opened, saved or last asked about
    /// The hash of the file's version that the work here is based on: opened, saved or
    /// reloaded here, or kept against after the user was asked about it. The watch moves
    /// disk_ to another program's version as soon as it sees it, before the user answers;
    /// the recovery file records this one, so that a restore asks about that version.
    QByteArray seenHash_;
    PathWatch* sceneWatch_ = nullptr;
    TextureFileWatch* textureWatch_ = nullptr;  ///< the scene's texture files
    QPointer<QMessageBox> reloadBox_;           ///< askToReload's question, while it is open
    bool viewportInstalled_ = false;
    bool terminating_ = false;       ///< terminate() is closing the window
    bool offeringRecovery_ = false;  ///< offerRecovery's question is open
    /// Held while this studio runs: its recovery file is not left over (leftRecoveryFile).
    QLockFile recoveryLock_;
};

}  // namespace irt::studio
