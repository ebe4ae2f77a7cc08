// SPDX-License-Identifier: MIT
//
// The studio's GL context for the reprojection id buffer (SPEC 5): a QOpenGLContext of the
// viewport, shared with Qt's global share context (so with the viewport's own widget
// contexts), made on the render thread and current there on an offscreen surface. The core
// reaches GL only through irt::GlContext's loader (QOpenGLContext::getProcAddress), so the
// id buffer code does not know that Qt made this context.
//
// Threads: the surface is created on the GUI thread (Qt requires it) and lives as long as
// the viewport; the context is created, made current and destroyed on the render thread.
#pragma once

#include "gl/id_buffer.h"

class QOffscreenSurface;

namespace irt::ui {

/// An id rasterizer in a Qt context on `surface`, made on the calling thread; null with the
/// reason in *why when Qt has no OpenGL here (the offscreen platform) or it lacks GL 3.3.
std::unique_ptr<IdRasterizer> createQtIdRasterizer(QOffscreenSurface* surface, std::string* why);

}  // namespace irt::ui
