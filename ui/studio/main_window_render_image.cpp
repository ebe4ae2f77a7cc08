// SPDX-License-Identifier: MIT
//
// MainWindow's File ▸ Render Image: the settings dialog, and the progress window around an
// ImageRender (studio/image_render.h) with its three endings.
#include <QDir>
#include <QFileInfo>
#include <QProgressDialog>
#include <QStatusBar>
#include <memory>
#include <vector>

#include "studio/image_render.h"
#include "studio/main_window.h"

namespace irt::studio {

void MainWindow::askRenderImage() {
    if (imageRender_->running()) {
        statusBar()->showMessage(tr("An image is rendering already."), 5000);
        return;
    }
    // Next to the scene, named after it, unless it has no file yet.
    const QFileInfo scene(doc_->filePath());
    QString start = lastRenderPath_;
    if (start.isEmpty())
        start = doc_->filePath().isEmpty()
                    ? QDir::current().filePath(QStringLiteral("untitled.png"))
                    : scene.dir().filePath(scene.completeBaseName() + ".png");
    ImageRenderSettings initial = ImageRenderSettings::of(doc_->description(), start);
    initial.threads = prefs_.threads;
    initial.memoryLimitBytes = std::size_t(prefs_.memoryCapMiB) << 20;
    initial.minPixels = prefs_.minPixels;
    RenderImageDialog dialog(
        initial,
        [this](const QString& from) {
            return askSavePath(tr("Render image to"), from,
                               {tr("PNG (*.png)"), tr("OpenEXR (*.exr)")});
        },
        this);
    if (dialog.exec() == QDialog::Accepted)
        renderImage(dialog.settings());
}

bool MainWindow::renderImage(const ImageRenderSettings& settings) {
    if (const QString problem = settings.problem(); !problem.isEmpty()) {
        showError(tr("Cannot render image"), problem);
        return false;
    }
    if (!imageRender_->start(doc_->snapshot(), settings)) {
        statusBar()->showMessage(tr("An image is rendering already."), 5000);
        return false;
    }
    lastRenderPath_ = settings.path;
    const QString name = QFileInfo(settings.path).fileName();
    logInfo(tr("Rendering %1 (%2×%3)").arg(settings.path).arg(settings.width).arg(settings.height));
    // Not modal: the scene stays usable while the image renders (of the scene as it was).
    auto* progress = new QProgressDialog(tr("Rendering %1…").arg(name), tr("Cancel"), 0, 100, this);
    progress->setObjectName("renderProgress");
    progress->setWindowTitle(tr("Render image"));
    progress->setWindowModality(Qt::NonModal);
    progress->setAutoClose(false);
    progress->setAutoReset(false);
    progress->setMinimumDuration(300);
    progress->setValue(0);
    // Tiles in flight still report after Cancel: a hidden dialog is not shown again.
    connect(imageRender_, &ImageRender::progress, progress, [progress](double f) {
        if (!progress->wasCanceled())
            progress->setValue(int(f * 100.0));
    });
    connect(imageRender_, &ImageRender::stage, progress, [progress, name](const QString& what) {
        if (!progress->wasCanceled())
            progress->setLabelText(tr("%1: %2").arg(name, what));
    });
    connect(progress, &QProgressDialog::canceled, imageRender_, &ImageRender::cancel);
    // This render's three endings; whichever comes undoes all three.
    auto endings = std::make_shared<std::vector<QMetaObject::Connection>>();
    auto done = [progress, endings] {
        for (const auto& c : *endings) disconnect(c);
        progress->deleteLater();  // and with it its connections
    };
    endings->push_back(connect(imageRender_, &ImageRender::finished, this,
                               [this, done](const QString& path, const QString& summary) {
                                   done();
                                   logInfo(tr("Rendered %1: %2").arg(path, summary));
                                   statusBar()->showMessage(tr("Rendered %1").arg(path), 8000);
                               }));
    endings->push_back(
        connect(imageRender_, &ImageRender::failed, this, [this, done](const QString& message) {
            done();
            showError(tr("Cannot render image"), message);
        }));
    endings->push_back(
        connect(imageRender_, &ImageRender::cancelled, this, [this, done, path = settings.path] {
            done();
            logInfo(tr("Render of %1 cancelled; nothing written").arg(path));
            statusBar()->showMessage(tr("Render cancelled"), 5000);
        }));
    return true;
}

}  // namespace irt::studio
