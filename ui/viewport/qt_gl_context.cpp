// SPDX-License-Identifier: MIT
#include "viewport/qt_gl_context.h"

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>

#include "util/error.h"

namespace irt::ui {
namespace {

class QtGlContext final : public GlContext {
public:
    QtGlContext(std::unique_ptr<QOpenGLContext> context, QOffscreenSurface* surface)
        : context_(std::move(context)), surface_(surface) {}
    bool makeCurrent() override { return context_->makeCurrent(surface_); }
    void doneCurrent() override { context_->doneCurrent(); }
    GlLoader loader() const override {
        QOpenGLContext* c = context_.get();
        return [c](const char* name) { return reinterpret_cast<GlProc>(c->getProcAddress(name)); };
    }
    std::string description() const override { return "Qt OpenGL context (studio viewport)"; }

private:
    std::unique_ptr<QOpenGLContext> context_;
    QOffscreenSurface* surface_;
};

}  // namespace

std::unique_ptr<IdRasterizer> createQtIdRasterizer(QOffscreenSurface* surface, std::string* why) {
    if (!surface || !surface->isValid()) {
        *why = "no offscreen surface for OpenGL";
        return nullptr;
    }
    auto context = std::make_unique<QOpenGLContext>();
    QSurfaceFormat format = surface->format();
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    context->setFormat(format);
    context->setShareContext(QOpenGLContext::globalShareContext());
    if (!context->create()) {
        *why = "Qt could not create an OpenGL 3.3 context";
        return nullptr;
    }
    try {
        return std::make_unique<GlIdRasterizer>(
            std::make_unique<QtGlContext>(std::move(context), surface));
    } catch (const Error& e) {
        *why = e.what();
        return nullptr;
    }
}

}  // namespace irt::ui
