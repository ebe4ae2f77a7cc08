// SPDX-License-Identifier: MIT
#include "studio/image_render.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <atomic>
#include <chrono>

#include "image/image.h"
#include "interp/interp_renderer.h"
#include "render/camera.h"
#include "render/scene.h"
#include "scene/load.h"
#include "studio/widgets.h"
#include "util/error.h"
#include "util/vector_state.h"

namespace irt::studio {

ImageRenderSettings ImageRenderSettings::of(const SceneDescription& scene, const QString& path) {
    ImageRenderSettings s;
    s.width = scene.settings.width;
    s.height = scene.settings.height;
    s.epsilon = scene.settings.epsilon;
    s.path = path;
    return s;
}

QString ImageRenderSettings::problem() const {
    // The scene format's limits on a frame's size (settings.width and height).
    if (width < 1 || width > kMaxImageSize || height < 1 || height > kMaxImageSize)
        return QObject::tr("The size must be 1 to %1 pixels each way.").arg(kMaxImageSize);
    // The scene format's range for settings.epsilon, as `irt render --epsilon` has it.
    if (interp && !(epsilon >= kMinEpsilon && epsilon <= kMaxEpsilon))
        return QObject::tr("ε must be %1 to %2.").arg(kMinEpsilon).arg(kMaxEpsilon);
    if (path.isEmpty())
        return QObject::tr("Choose the file to write.");
    if (!isWritableImagePath(path.toStdString()))
        return QObject::tr("%1: the file must be .png or .exr.").arg(path);
    const QFileInfo folder(QFileInfo(path).absolutePath());
    if (!folder.isDir())
        return QObject::tr("The folder %1 does not exist.").arg(folder.filePath());
    if (!folder.isWritable())
        return QObject::tr("The folder %1 cannot be written to.").arg(folder.filePath());
    return {};
}

RenderImageDialog::RenderImageDialog(const ImageRenderSettings& initial,
                                     std::function<QString(const QString&)> browse, QWidget* parent)
    : QDialog(parent), initial_(initial) {
    setWindowTitle(tr("Render image"));
    auto* form = new QFormLayout;
    width_ = makeWholeField(1, kMaxImageSize, this);
    height_ = makeWholeField(1, kMaxImageSize, this);
    width_->setObjectName("renderWidth");
    height_->setObjectName("renderHeight");
    width_->setValue(initial.width);
    height_->setValue(initial.height);
    auto* size = new QHBoxLayout;
    size->addWidget(width_);
    size->addWidget(new QLabel(QStringLiteral("×"), this));
    size->addWidget(height_);
    size->addStretch(1);
    form->addRow(tr("Size (pixels)"), size);
    renderer_ = new ChoiceField(this);
    renderer_->setObjectName("renderRenderer");
    renderer_->addItem(tr("Interpolants, every pixel within ε of the ray tracer"), true);
    renderer_->addItem(tr("Ray tracer (base)"), false);
    renderer_->setCurrentIndex(initial.interp ? 0 : 1);
    form->addRow(tr("Renderer"), renderer_);
    epsilon_ = makeNumberField(kMinEpsilon, kMaxEpsilon, this);
    epsilon_->setObjectName("renderEpsilon");
    epsilon_->setValue(initial.epsilon);
    form->addRow(tr("ε"), epsilon_);
    connect(renderer_, &QComboBox::currentIndexChanged, this,
            [this](int) { epsilon_->setEnabled(renderer_->currentData().toBool()); });
    epsilon_->setEnabled(initial.interp);
    path_ = new QLineEdit(initial.path, this);
    path_->setObjectName("renderPath");
    auto* pick = new QPushButton(tr("Browse…"), this);
    connect(pick, &QPushButton::clicked, this, [this, browse = std::move(browse)] {
        const QString chosen = browse(path_->text());
        if (chosen.isEmpty())
            return;
        path_->setText(chosen);
        confirmed_ = chosen;
    });
    auto* file = new QHBoxLayout;
    file->addWidget(path_, 1);
    file->addWidget(pick);
    form->addRow(tr("File"), file);
    problem_ = new QLabel(this);
    problem_->setObjectName("renderProblem");
    problem_->setWordWrap(true);
    problem_->setStyleSheet(QStringLiteral("color: #c03030;"));
    problem_->hide();
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("Render"));
    connect(buttons, &QDialogButtonBox::accepted, this, &RenderImageDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(problem_);
    layout->addWidget(buttons);
}

ImageRenderSettings RenderImageDialog::settings() const {
    ImageRenderSettings s = initial_;  // threads and the cache's settings: Preferences'
    s.width = width_->value();
    s.height = height_->value();
    s.interp = renderer_->currentData().toBool();
    s.epsilon = epsilon_->value();
    // A name typed without a folder goes beside the file first proposed (the scene's
    // folder), not into whatever folder the studio was started from.
    QString typed = path_->text().trimmed();
    // A name typed without a type is a PNG, as the file dialogs would make it.
    const QString name = QFileInfo(typed).fileName();
    if (!name.isEmpty() && QFileInfo(typed).suffix().isEmpty())
        typed += name.endsWith('.') ? QStringLiteral("png") : QStringLiteral(".png");
    s.path = typed.isEmpty() || QDir::isAbsolutePath(typed)
                 ? typed
                 : QFileInfo(initial_.path).absoluteDir().absoluteFilePath(typed);
    return s;
}

void RenderImageDialog::accept() {
    const QString problem = settings().problem();
    problem_->setText(problem);
    problem_->setVisible(!problem.isEmpty());
    if (!problem.isEmpty())
        return;
    const QString path = settings().path;
    if (QFileInfo::exists(path) && path != confirmed_ &&
        QMessageBox::question(
            this, tr("Replace file"), tr("%1 exists already. Replace it?").arg(path),
            QMessageBox::Yes | QMessageBox::No, QMessageBox::No) != QMessageBox::Yes)
        return;
    QDialog::accept();
}

namespace {

/// Progress from the tile threads, passed on to the GUI thread once per whole percent.
class ProgressRelay : public RenderObserver {
public:
    explicit ProgressRelay(ImageRender* target) : target_(target) {}
    void onProgress(double fraction) override {
        const int percent = int(fraction * 100.0);
        if (percent <= last_.exchange(percent))
            return;
        QMetaObject::invokeMethod(
            target_, [t = target_, fraction] { Q_EMIT t->progress(fraction); },
            Qt::QueuedConnection);
    }

private:
    ImageRender* target_;
    std::atomic<int> last_{-1};
};

}  // namespace

ImageRender::ImageRender(QObject* parent) : QObject(parent) {}

ImageRender::~ImageRender() {
    cancel();
    join();
}

void ImageRender::join() {
    if (worker_.joinable())
        worker_.join();
}

void ImageRender::cancel() {
    if (cancel_)
        cancel_->cancel();
}

bool ImageRender::start(std::shared_ptr<const SceneDescription> scene,
                        const ImageRenderSettings& settings) {
    if (running_)
        return false;
    join();  // the last render's thread has sent its final signal and is ending
    running_ = true;
    cancel_ = std::make_shared<CancelToken>();
    // Queued to this object, so nothing arrives once it is gone; `running_` is cleared
    // on the GUI thread, just before the final signal.
    auto post = [this](std::function<void()> f) {
        QMetaObject::invokeMethod(
            this,
            [this, f = std::move(f)] {
                running_ = false;
                f();
            },
            Qt::QueuedConnection);
    };
    auto say = [this](const QString& what) {
        QMetaObject::invokeMethod(
            this, [this, what] { Q_EMIT stage(what); }, Qt::QueuedConnection);
    };
    worker_ =
        std::thread([this, scene = std::move(scene), s = settings, cancel = cancel_, post, say] {
            clearUpperVectorState();  // the thread starts with the GUI thread's registers
            try {
                const auto t0 = std::chrono::steady_clock::now();
                say(tr("Building the scene (textures, acceleration structure)…"));
                const Scene built(*scene);
                say(tr("Rendering…"));
                const Camera camera(scene->camera, s.width, s.height);
                RenderOptions options;
                options.threads = s.threads;
                ProgressRelay relay(this);
                FrameResult frame;
                QString what;
                if (s.interp) {
                    InterpOptions io;
                    io.epsilon = s.epsilon;
                    io.memoryLimitBytes = s.memoryLimitBytes;
                    io.minPixels = s.minPixels;
                    InterpRenderer renderer(built, io);
                    InterpFrame f = renderer.render(camera, options, &relay, cancel.get());
                    const double n = double(s.width) * s.height;
                    what = tr("interpolants at ε %1, %2% of the pixels interpolated")
                               .arg(s.epsilon)
                               .arg(100.0 * f.paths[size_t(PixelPath::Interpolate)] / n, 0, 'f', 1);
                    frame = std::move(f.frame);
                } else {
                    frame = renderBase(built, camera, options, &relay, cancel.get());
                    what = tr("ray tracer");
                }
                if (frame.cancelled || cancel->cancelled()) {
                    post([this] { Q_EMIT cancelled(); });
                    return;
                }
                say(tr("Writing %1…").arg(s.path));
                writeImage(frame.image, s.path.toStdString());
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                const QString summary = tr("%1×%2, %3, in %4 s")
                                            .arg(s.width)
                                            .arg(s.height)
                                            .arg(what)
                                            .arg(seconds, 0, 'f', 2);
                post([this, path = s.path, summary] { Q_EMIT finished(path, summary); });
            } catch (const std::exception& e) {
                // An Error names the file and place; anything else (memory for a huge image)
                // still ends the render with a message, not the studio.
                const QString message = QString::fromStdString(e.what());
                post([this, message] { Q_EMIT failed(message); });
            }
        });
    return true;
}

}  // namespace irt::studio
