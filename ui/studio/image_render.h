// SPDX-License-Identifier: MIT
//
// File ▸ Render Image: the scene rendered to a file at a chosen size, as `irt render`
// does it, apart from the viewport. ImageRenderSettings says what to render;
// RenderImageDialog asks for it (size, renderer, ε and file, defaulting to the scene's
// settings); ImageRender renders a snapshot of the scene on a worker thread of its own,
// reports progress, can be cancelled, and writes the file atomically. The viewport keeps
// rendering meanwhile and edits may go on: the image is of the scene as it was at the start.
#pragma once

#include <QDialog>
#include <QObject>
#include <QString>
#include <cstddef>
#include <functional>
#include <memory>
#include <thread>

#include "render/renderer.h"
#include "scene/description.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace irt::studio {

struct ImageRenderSettings {
    int width = 640, height = 480;
    bool interp = true;    ///< the interpolant renderer (bounded by ε); else the base tracer
    double epsilon = 0.1;  ///< the error bound of the interpolant renderer
    int threads = 0;       ///< 0: all cores
    std::size_t memoryLimitBytes = 0;  ///< the interpolant cache's cap (0: none), SPEC 7
    double minPixels = 200.0;          ///< the cost model's threshold, SPEC 6
    QString path;                      ///< .png or .exr

    /// The scene's own settings (size and ε), to `path`.
    static ImageRenderSettings of(const SceneDescription& scene, const QString& path);
    /// Empty when these can be rendered, else what is wrong with them.
    QString problem() const;
};

/// Asks for the settings of a render to file. `browse(start)` asks for a file name (empty:
/// cancelled). Render is refused, with the reason shown, until ImageRenderSettings::problem()
/// has nothing to say; a file typed in that exists already is replaced only once the user
/// says so (one chosen with `browse` was asked about there). A name typed without a folder
/// is taken in the folder of the file first proposed.
class RenderImageDialog : public QDialog {
    Q_OBJECT
public:
    RenderImageDialog(const ImageRenderSettings& initial,
                      std::function<QString(const QString&)> browse, QWidget* parent = nullptr);
    ImageRenderSettings settings() const;
    void accept() override;

private:
    QSpinBox *width_, *height_;
    QComboBox* renderer_;
    QDoubleSpinBox* epsilon_;
    QLineEdit* path_;
    QLabel* problem_;
    ImageRenderSettings initial_;
    QString confirmed_;  ///< the file browse() returned: its replacement was asked about
};

class ImageRender : public QObject {
    Q_OBJECT
public:
    explicit ImageRender(QObject* parent = nullptr);
    /// Cancels a render in progress and waits for its thread.
    ~ImageRender() override;

    /// Starts rendering `scene` (false, doing nothing, while a render is in progress).
    bool start(std::shared_ptr<const SceneDescription> scene, const ImageRenderSettings& settings);
    /// Stops the render in progress; nothing is written, and cancelled() follows.
    void cancel();
    bool running() const { return running_; }

Q_SIGNALS:
    /// How far the render is, in [0, 1].
    void progress(double fraction);
    /// What it is doing now: building the scene (textures read, BVH built), rendering,
    /// writing the file.
    void stage(const QString& what);
    /// The file is written: what was rendered, and how long it took.
    void finished(const QString& path, const QString& summary);
    /// Nothing was written: the scene could not be built, or the file not written.
    void failed(const QString& message);
    void cancelled();

private:
    void join();

    std::thread worker_;
    std::shared_ptr<CancelToken> cancel_;
    bool running_ = false;  ///< GUI thread only: set by start, cleared by the final signal
};

}  // namespace irt::studio
